#pragma once
// Limits shared by the command line, the studio and project files, written once so that a value one
// of them writes is accepted by the others (a seed shown in a result's name can be typed back).

namespace ms::limits {

// Seeds are non-negative and fit a Qt spin box (int). Sample k of a run uses seed + k, so the
// first seed of a run of n samples may be at most kMaxSeed - (n - 1).
inline constexpr long long kMaxSeed = 2147483647LL; // 2^31 - 1

} // namespace ms::limits
