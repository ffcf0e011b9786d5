// A FILE* that writes into memory (open_memstream), for the tests of the
// capture backends, which write to a FILE*: text() closes it and returns
// everything written.
#pragma once
#include <cstdio>
#include <cstdlib>
#include <string>

namespace mien::test {

class MemoryFile {
 public:
  MemoryFile() : file_(open_memstream(&data_, &size_)) {}
  ~MemoryFile() {
    close();
    std::free(data_);
  }
  MemoryFile(const MemoryFile&) = delete;
  MemoryFile& operator=(const MemoryFile&) = delete;

  std::FILE* get() const { return file_; }  // nullptr: open_memstream failed
  std::string text() {
    close();
    return data_ != nullptr ? std::string(data_, size_) : std::string();
  }

 private:
  void close() {
    if (file_ != nullptr) std::fclose(file_);
    file_ = nullptr;
  }
  char* data_ = nullptr;
  std::size_t size_ = 0;
  std::FILE* file_;
};

}  // namespace mien::test
