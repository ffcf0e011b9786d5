// The source that builds the tests' precompiled header (mien_test_pch in
// tests/CMakeLists.txt); nothing of its own.
