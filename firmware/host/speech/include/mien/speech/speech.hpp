// mien speech front-end (hosted): everything.
#pragma once

#include "mien/speech/espeak.hpp"
#include "mien/speech/phones.hpp"
#include "mien/diagnostic.hpp"
#include "mien/speech/segment.hpp"
#include "mien/speech/textgrid.hpp"
#include "mien/speech/viseme.hpp"
#include "mien/speech/wav.hpp"
