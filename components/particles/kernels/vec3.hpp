#pragma once
// A plain 3-vector for the contact kernels. The kernels run tens of millions of times a second;
// with three doubles in a struct the compiler keeps everything in scalar registers and schedules
// freely, where Eigen's fixed-size 3-vectors split into a 2-wide packet plus a scalar with
// shuffles in between (measured: ~3x the instructions per contact).
#include <Eigen/Core>

#define VB_DEM_INLINE [[gnu::always_inline]] inline

namespace vb::dem {

struct Vec3 {
  double x = 0.0, y = 0.0, z = 0.0;
  Vec3() = default;
  constexpr Vec3(double a, double b, double c) : x(a), y(b), z(c) {}
  Vec3(const Eigen::Vector3d& v) : x(v.x()), y(v.y()), z(v.z()) {}  // NOLINT: implicit on purpose
  Eigen::Vector3d eigen() const { return {x, y, z}; }
};

VB_DEM_INLINE Vec3 operator+(Vec3 a, Vec3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
VB_DEM_INLINE Vec3 operator-(Vec3 a, Vec3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
VB_DEM_INLINE Vec3 operator-(Vec3 a) { return {-a.x, -a.y, -a.z}; }
VB_DEM_INLINE Vec3 operator*(double s, Vec3 a) { return {s * a.x, s * a.y, s * a.z}; }
VB_DEM_INLINE Vec3 operator*(Vec3 a, double s) { return {s * a.x, s * a.y, s * a.z}; }
VB_DEM_INLINE Vec3& operator+=(Vec3& a, Vec3 b) { a.x += b.x, a.y += b.y, a.z += b.z; return a; }
VB_DEM_INLINE Vec3& operator-=(Vec3& a, Vec3 b) { a.x -= b.x, a.y -= b.y, a.z -= b.z; return a; }
VB_DEM_INLINE double dot(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
VB_DEM_INLINE double norm2(Vec3 a) { return dot(a, a); }
VB_DEM_INLINE Vec3 cross(Vec3 a, Vec3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
VB_DEM_INLINE bool is_zero(Vec3 a) { return a.x == 0.0 && a.y == 0.0 && a.z == 0.0; }

}  // namespace vb::dem
