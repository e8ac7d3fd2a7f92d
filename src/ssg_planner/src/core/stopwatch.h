#pragma once
/// @file stopwatch.h
/// (Private to ssg_core.) The wall clock that the planner's stage times are read from.

#include <chrono>

namespace ssg
{
using Clock = std::chrono::steady_clock;

/// From @p a to @p b [ms].
inline double ms(Clock::time_point a, Clock::time_point b)
{
  return std::chrono::duration<double, std::milli>(b - a).count();
}
}  // namespace ssg
