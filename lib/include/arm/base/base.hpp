// Part `base`: the vocabulary every part shares.
//
// What it is: units (radians and mm inside the library, degrees at the edges), time
// (nanoseconds), the ranges every number read from outside must lie in (number_range.hpp) and
// the one checked conversion of a double to an integer (checked_int.hpp), and the escaping of
// text in the XML the library writes (xml_text.hpp). What it may include: the C++ standard library only; it does no I/O.
#pragma once

#include "arm/base/checked_int.hpp"
#include "arm/base/number_range.hpp"
#include "arm/base/time.hpp"
#include "arm/base/units.hpp"
#include "arm/base/xml_text.hpp"
