// Multi-start: K local searches from quasi-random starts, run as parallel TBB tasks, each with
// its own nlopt::opt.
//
// Starts: start 0 is the initial design; start k >= 1 is point k of the Halton sequence
// (radical inverses in the first n primes), shifted by a random offset modulo 1 per dimension
// (Cranley-Patterson rotation, std::mt19937_64 seeded with the seed) and mapped into the
// bounds. Search k gets max_evaluations / K evaluations (the first max_evaluations % K one
// more) and the seed seed + k. Nothing depends on the thread count or on the order in which
// searches finish, so the same seed gives the same searches and the same best design.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <vector>

#include "study/optimize/nlopt_driver.hpp"

namespace tkasim::study {

std::vector<std::vector<double>> makeStartPoints(const std::vector<double>& lower,
                                                 const std::vector<double>& upper,
                                                 const std::vector<double>& x0, int count,
                                                 std::uint64_t seed);

// The function of search k (its start index is passed along, for the record).
using StartPointFunction = std::function<PointValue(const std::vector<double>& x, int start)>;

// Runs `starts` searches of settings.algorithm (a local one) in an arena of `threads` threads
// (0: all cores). Returns one outcome per search, in start order. Rethrows the first exception
// of a search after every search has stopped.
std::vector<SearchOutcome> runMultistart(const SearchSettings& settings, int starts, int threads,
                                         const StartPointFunction& function,
                                         const std::atomic<bool>* stop);

}  // namespace tkasim::study
