#pragma once
// Boost.Asio 1.74's awaitable.hpp uses std::exchange without including <utility> (fails under GCC 12 in C++20).
#include <utility>

#include <boost/asio.hpp>
