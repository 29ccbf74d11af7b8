// Rotation channels are Euler angles in degrees. They are unwrapped before fitting so that a
// curve never has to jump 360 degrees, and errors between angles are taken modulo 360.
#pragma once

#include <span>

#include "keyfit/clip.h"

namespace keyfit {

// Adds whole turns to samples so that no two consecutive frames differ by more than 180
// degrees. Every sample keeps its angle modulo 360, so every pose is unchanged. A step of
// exactly 180 degrees is unwrapped upwards, so unwrapping twice gives what unwrapping once does.
void unwrap_angles(std::span<double> degrees);
void unwrap_rotations(Clip& clip);

// The difference a - b brought into [-180, 180).
double angle_difference(double a_degrees, double b_degrees);

}  // namespace keyfit
