#pragma once

namespace ehtm {

/// The way a path wraps round a cylinder: the shorter way, or a fixed sense
/// about its axis (positive: counter-clockwise). A fixed sense keeps a path
/// on its anatomical side past 180 deg of wrap, where the shorter way flips.
enum class WrapSense { kShorter, kPositive, kNegative };

}  // namespace ehtm
