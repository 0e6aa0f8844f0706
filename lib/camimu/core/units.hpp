// Angle units: the one definition of pi and of the degree/radian factors.
#pragma once

namespace camimu {

constexpr double kPi = 3.14159265358979323846;  // the value of M_PI, without relying on it
constexpr double kRadToDeg = 180.0 / kPi;
constexpr double kDegToRad = kPi / 180.0;

}  // namespace camimu
