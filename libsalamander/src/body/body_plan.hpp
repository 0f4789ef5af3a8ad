#pragma once
// The body plan: named indices of the salamander's segments, limbs and muscles (DESIGN 4-5),
// so that no code encodes the plan as bare numbers. No Simbody here.
//
// Segment order (SegmentNames()): the 15 axial segments from head to tail tip, then per limb
// (lf, rf, lh, rh) its thigh and its shank.
#include <cstddef>

namespace salamander::body {

enum Segment : size_t {
  kHead = 0,
  kNeck = 1,
  kTrunk4 = 2,
  kTrunk3 = 3,
  kTrunk2 = 4,
  kTrunk1 = 5,
  kTrunk0 = 6,
  kTail7 = 7,
  kTail0 = 14,
};

inline constexpr size_t kNumAxialSegments = 15;  ///< head, neck, trunk4..0, tail7..0
inline constexpr size_t kNumLimbs = 4;           ///< lf, rf, lh, rh
inline constexpr size_t kNumLegSegments = 2 * kNumLimbs;
inline constexpr size_t kNumSegments = kNumAxialSegments + kNumLegSegments;
inline constexpr size_t kFirstLegSegment = kNumAxialSegments;
inline constexpr size_t kNumMuscles = 52;  ///< 14 axial pairs + 4 limbs x 3 pairs
inline constexpr size_t kNumJoints = 27;   ///< 14 axial yaw joints, tail pitch, 4 limbs x 3
/// Gravity of the world (DESIGN 3), m/s^2: the force element, weight-relative thresholds and
/// the runaway-energy limit all use this one value.
inline constexpr double kGravity = 9.81;

/// The free root of the multibody tree.
inline constexpr Segment kRoot = kTrunk2;
/// The trunk: trunk4 (rostral) .. trunk0 (caudal).
inline constexpr Segment kFirstTrunk = kTrunk4, kLastTrunk = kTrunk0;
inline constexpr size_t kNumTrunkSegments = kLastTrunk - kFirstTrunk + 1;
/// Head, neck and trunk: the segments that must stay clear of the ground (the tail slides).
inline constexpr size_t kNumHeadNeckTrunk = kLastTrunk + 1;
/// The body axis used for the heading runs from trunk0 to trunk4.
inline constexpr Segment kHeadingFront = kTrunk4, kHeadingBack = kTrunk0;

inline constexpr bool IsAxial(size_t seg) { return seg < kNumAxialSegments; }
inline constexpr bool IsTail(size_t seg) { return seg >= kTail7 && seg <= kTail0; }
inline constexpr bool IsFore(size_t limb) { return limb < 2; }
/// +1 for the left limbs (lf, lh: +y), -1 for the right ones.
inline constexpr double Side(size_t limb) { return limb % 2 == 0 ? 1.0 : -1.0; }
inline constexpr size_t Thigh(size_t limb) { return kFirstLegSegment + 2 * limb; }
inline constexpr size_t Shank(size_t limb) { return kFirstLegSegment + 2 * limb + 1; }
/// The limb a leg segment belongs to, and whether it is the thigh.
inline constexpr size_t LimbOf(size_t leg_seg) { return (leg_seg - kFirstLegSegment) / 2; }
inline constexpr bool IsThigh(size_t leg_seg) { return (leg_seg - kFirstLegSegment) % 2 == 0; }

}  // namespace salamander::body
