// Small fixed-size vector math for the shared core (no CUDA headers, no allocation).
#pragma once

#include <cmath>

#include "core/platform.h"

namespace volcast::core {

struct Vec3 {
  float x = 0, y = 0, z = 0;
};

struct Vec4 {
  float x = 0, y = 0, z = 0, w = 0;
};

struct Int3 {
  int x = 0, y = 0, z = 0;
};

VOLCAST_HDI Vec3 make3(float x, float y, float z) {
  return Vec3{x, y, z};
}
VOLCAST_HDI Vec3 splat3(float s) {
  return Vec3{s, s, s};
}
VOLCAST_HDI Vec4 make4(float x, float y, float z, float w) {
  return Vec4{x, y, z, w};
}

VOLCAST_HDI Vec3 operator+(Vec3 a, Vec3 b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
VOLCAST_HDI Vec3 operator-(Vec3 a, Vec3 b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
VOLCAST_HDI Vec3 operator-(Vec3 a) {
  return {-a.x, -a.y, -a.z};
}
VOLCAST_HDI Vec3 operator*(Vec3 a, Vec3 b) {
  return {a.x * b.x, a.y * b.y, a.z * b.z};
}
VOLCAST_HDI Vec3 operator/(Vec3 a, Vec3 b) {
  return {a.x / b.x, a.y / b.y, a.z / b.z};
}
VOLCAST_HDI Vec3 operator*(Vec3 a, float s) {
  return {a.x * s, a.y * s, a.z * s};
}
VOLCAST_HDI Vec3 operator*(float s, Vec3 a) {
  return {a.x * s, a.y * s, a.z * s};
}
VOLCAST_HDI Vec3 operator/(Vec3 a, float s) {
  return a * (1.0f / s);
}
VOLCAST_HDI Vec3& operator+=(Vec3& a, Vec3 b) {
  return a = a + b;
}

VOLCAST_HDI Vec4 operator+(Vec4 a, Vec4 b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z, a.w + b.w};
}
VOLCAST_HDI Vec4 operator*(Vec4 a, float s) {
  return {a.x * s, a.y * s, a.z * s, a.w * s};
}

VOLCAST_HDI float dot(Vec3 a, Vec3 b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
VOLCAST_HDI Vec3 cross(Vec3 a, Vec3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
VOLCAST_HDI float length(Vec3 a) {
  return sqrtf(dot(a, a));
}
VOLCAST_HDI Vec3 normalize(Vec3 a) {
  const float len = length(a);
  return len > 0.0f ? a * (1.0f / len) : a;
}
VOLCAST_HDI float minf(float a, float b) {
  return a < b ? a : b;
}
VOLCAST_HDI float maxf(float a, float b) {
  return a > b ? a : b;
}
VOLCAST_HDI float clampf(float v, float lo, float hi) {
  return minf(maxf(v, lo), hi);
}
VOLCAST_HDI float lerpf(float a, float b, float t) {
  return a + (b - a) * t;
}
VOLCAST_HDI Vec3 min3(Vec3 a, Vec3 b) {
  return {minf(a.x, b.x), minf(a.y, b.y), minf(a.z, b.z)};
}
VOLCAST_HDI Vec3 max3(Vec3 a, Vec3 b) {
  return {maxf(a.x, b.x), maxf(a.y, b.y), maxf(a.z, b.z)};
}
VOLCAST_HDI float minComponent(Vec3 a) {
  return minf(a.x, minf(a.y, a.z));
}
VOLCAST_HDI float maxComponent(Vec3 a) {
  return maxf(a.x, maxf(a.y, a.z));
}

}  // namespace volcast::core
