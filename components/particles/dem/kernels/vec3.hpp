#pragma once
// A plain 3-vector for the contact kernels, over a scalar type T that is either double or a SIMD
// pack of doubles (simd.hpp): the same kernel code then runs one contact at a time (walls) or a
// pack of contacts at once (the particle-pair loop). Three named members instead of Eigen's
// fixed-size vectors keep everything in registers (Eigen's 3-vectors split into a 2-wide packet
// and a scalar with shuffles in between: measured ~3x the instructions per contact).
#include <Eigen/Core>

#define VB_DEM_INLINE [[gnu::always_inline]] inline

namespace vb::dem {

template <class T>
struct Vec3T {
  T x{}, y{}, z{};
  Vec3T() = default;
  constexpr Vec3T(T a, T b, T c) : x(a), y(b), z(c) {}
};

struct Vec3 : Vec3T<double> {
  using Vec3T<double>::Vec3T;
  Vec3() = default;
  Vec3(const Vec3T<double>& v) : Vec3T<double>(v) {}                      // NOLINT
  Vec3(const Eigen::Vector3d& v) : Vec3T<double>(v.x(), v.y(), v.z()) {}  // NOLINT
  Eigen::Vector3d eigen() const { return {x, y, z}; }
};

template <class T> VB_DEM_INLINE Vec3T<T> operator+(const Vec3T<T>& a, const Vec3T<T>& b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
template <class T> VB_DEM_INLINE Vec3T<T> operator-(const Vec3T<T>& a, const Vec3T<T>& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
template <class T> VB_DEM_INLINE Vec3T<T> operator-(const Vec3T<T>& a) { return {-a.x, -a.y, -a.z}; }
template <class T> VB_DEM_INLINE Vec3T<T> operator*(const T& s, const Vec3T<T>& a) {
  return {s * a.x, s * a.y, s * a.z};
}
template <class T> VB_DEM_INLINE Vec3T<T>& operator+=(Vec3T<T>& a, const Vec3T<T>& b) {
  a.x += b.x, a.y += b.y, a.z += b.z;
  return a;
}
template <class T> VB_DEM_INLINE Vec3T<T>& operator-=(Vec3T<T>& a, const Vec3T<T>& b) {
  a.x -= b.x, a.y -= b.y, a.z -= b.z;
  return a;
}
template <class T> VB_DEM_INLINE T dot(const Vec3T<T>& a, const Vec3T<T>& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
template <class T> VB_DEM_INLINE T norm2(const Vec3T<T>& a) { return dot(a, a); }
template <class T> VB_DEM_INLINE Vec3T<T> cross(const Vec3T<T>& a, const Vec3T<T>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
// Vec3 (double) overloads, so that mixed Vec3 / Vec3T<double> expressions deduce.
VB_DEM_INLINE Vec3 operator+(const Vec3& a, const Vec3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
VB_DEM_INLINE Vec3 operator-(const Vec3& a, const Vec3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
VB_DEM_INLINE Vec3 operator-(const Vec3& a) { return {-a.x, -a.y, -a.z}; }
VB_DEM_INLINE Vec3 operator*(double s, const Vec3& a) { return {s * a.x, s * a.y, s * a.z}; }
VB_DEM_INLINE double dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
VB_DEM_INLINE double norm2(const Vec3& a) { return dot(a, a); }
VB_DEM_INLINE Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
VB_DEM_INLINE bool is_zero(const Vec3& a) { return a.x == 0.0 && a.y == 0.0 && a.z == 0.0; }

}  // namespace vb::dem
