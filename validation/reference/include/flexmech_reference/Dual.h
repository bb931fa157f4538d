#pragma once
/** @file
A minimal forward-mode dual number, Dual<T, N> = v + sum_k d_k eps_k with
eps_j eps_k = 0, written for the reference formulation (no external AD library).
T may itself be a Dual (nested duals give mixed second derivatives).

Only the operations the reference's Lagrangian needs are provided:
+ - * / with another Dual of the same type or a double, unary minus, sin, cos,
sqrt, atan2, asin. value() strips all levels of nesting.
*/
#include <array>
#include <cmath>
#include <type_traits>

namespace flexmech_reference {

template <class T, int N>
struct Dual {
  T v{};
  std::array<T, N> d{};
  Dual() = default;
  Dual(double x) : v(x) {}  // NOLINT: constants promote implicitly
  Dual(const T& x, const std::array<T, N>& dd) : v(x), d(dd) {}
  static Dual constant(const T& x) {
    Dual r;
    r.v = x;
    return r;
  }
  /// x with derivative 1 in direction k (derivative parts of lower levels zero).
  static Dual variable(const T& x, int k) {
    Dual r;
    r.v = x;
    r.d[k] = T(1.0);
    return r;
  }
};

template <class T>
struct IsDual {
  static constexpr bool value = false;
};
template <class T, int N>
struct IsDual<Dual<T, N>> {
  static constexpr bool value = true;
};

inline double value(double x) { return x; }
template <class T, int N>
double value(const Dual<T, N>& x) {
  return value(x.v);
}

template <class T, int N>
Dual<T, N> operator-(const Dual<T, N>& a) {
  Dual<T, N> r;
  r.v = -a.v;
  for (int k = 0; k < N; ++k) r.d[k] = -a.d[k];
  return r;
}
template <class T, int N>
Dual<T, N> operator+(const Dual<T, N>& a, const Dual<T, N>& b) {
  Dual<T, N> r;
  r.v = a.v + b.v;
  for (int k = 0; k < N; ++k) r.d[k] = a.d[k] + b.d[k];
  return r;
}
template <class T, int N>
Dual<T, N> operator-(const Dual<T, N>& a, const Dual<T, N>& b) {
  Dual<T, N> r;
  r.v = a.v - b.v;
  for (int k = 0; k < N; ++k) r.d[k] = a.d[k] - b.d[k];
  return r;
}
template <class T, int N>
Dual<T, N> operator*(const Dual<T, N>& a, const Dual<T, N>& b) {
  Dual<T, N> r;
  r.v = a.v * b.v;
  for (int k = 0; k < N; ++k) r.d[k] = a.d[k] * b.v + a.v * b.d[k];
  return r;
}
template <class T, int N>
Dual<T, N> operator/(const Dual<T, N>& a, const Dual<T, N>& b) {
  Dual<T, N> r;
  r.v = a.v / b.v;
  const T inv = T(1.0) / b.v;
  for (int k = 0; k < N; ++k) r.d[k] = (a.d[k] - r.v * b.d[k]) * inv;
  return r;
}
template <class T, int N>
Dual<T, N> operator+(const Dual<T, N>& a, double b) {
  Dual<T, N> r = a;
  r.v = r.v + b;
  return r;
}
template <class T, int N>
Dual<T, N> operator+(double b, const Dual<T, N>& a) {
  return a + b;
}
template <class T, int N>
Dual<T, N> operator-(const Dual<T, N>& a, double b) {
  Dual<T, N> r = a;
  r.v = r.v - b;
  return r;
}
template <class T, int N>
Dual<T, N> operator-(double b, const Dual<T, N>& a) {
  return -a + b;
}
template <class T, int N>
Dual<T, N> operator*(const Dual<T, N>& a, double b) {
  Dual<T, N> r;
  r.v = a.v * b;
  for (int k = 0; k < N; ++k) r.d[k] = a.d[k] * b;
  return r;
}
template <class T, int N>
Dual<T, N> operator*(double b, const Dual<T, N>& a) {
  return a * b;
}
template <class T, int N>
Dual<T, N> operator/(const Dual<T, N>& a, double b) {
  return a * (1.0 / b);
}
template <class T, int N>
Dual<T, N> operator/(double b, const Dual<T, N>& a) {
  return Dual<T, N>(b) / a;
}
template <class T, int N>
Dual<T, N>& operator+=(Dual<T, N>& a, const Dual<T, N>& b) {
  a = a + b;
  return a;
}
template <class T, int N>
Dual<T, N>& operator-=(Dual<T, N>& a, const Dual<T, N>& b) {
  a = a - b;
  return a;
}

// Mixed operations with the inner scalar T (when T is itself a Dual): a quantity that
// carries no derivative at the outer level (e.g. a shape function of the element length
// while differentiating with respect to the velocities) is kept in the cheaper type T.
template <class T>
using IfDual = std::enable_if_t<IsDual<T>::value, int>;
template <class T, int N, IfDual<T> = 0>
Dual<T, N> operator*(const Dual<T, N>& a, const T& b) {
  Dual<T, N> r;
  r.v = a.v * b;
  for (int k = 0; k < N; ++k) r.d[k] = a.d[k] * b;
  return r;
}
template <class T, int N, IfDual<T> = 0>
Dual<T, N> operator*(const T& b, const Dual<T, N>& a) {
  return a * b;
}
template <class T, int N, IfDual<T> = 0>
Dual<T, N> operator/(const Dual<T, N>& a, const T& b) {
  return a * (T(1.0) / b);
}
template <class T, int N, IfDual<T> = 0>
Dual<T, N> operator+(const Dual<T, N>& a, const T& b) {
  Dual<T, N> r = a;
  r.v = r.v + b;
  return r;
}
template <class T, int N, IfDual<T> = 0>
Dual<T, N> operator+(const T& b, const Dual<T, N>& a) {
  return a + b;
}
template <class T, int N, IfDual<T> = 0>
Dual<T, N> operator-(const Dual<T, N>& a, const T& b) {
  Dual<T, N> r = a;
  r.v = r.v - b;
  return r;
}
template <class T, int N, IfDual<T> = 0>
Dual<T, N> operator-(const T& b, const Dual<T, N>& a) {
  return -a + b;
}

using std::asin;
using std::atan2;
using std::cos;
using std::sin;
using std::sqrt;

// f(a) with f' given: chain rule on every direction.
template <class T, int N>
Dual<T, N> chain(const Dual<T, N>& a, const T& f, const T& df) {
  Dual<T, N> r;
  r.v = f;
  for (int k = 0; k < N; ++k) r.d[k] = df * a.d[k];
  return r;
}
template <class T, int N>
Dual<T, N> sin(const Dual<T, N>& a) {
  return chain(a, T(sin(a.v)), T(cos(a.v)));
}
template <class T, int N>
Dual<T, N> cos(const Dual<T, N>& a) {
  return chain(a, T(cos(a.v)), T(-sin(a.v)));
}
template <class T, int N>
Dual<T, N> sqrt(const Dual<T, N>& a) {
  const T s = sqrt(a.v);
  return chain(a, s, T(T(0.5) / s));
}
template <class T, int N>
Dual<T, N> asin(const Dual<T, N>& a) {
  return chain(a, T(asin(a.v)), T(T(1.0) / sqrt(T(1.0) - a.v * a.v)));
}
template <class T, int N>
Dual<T, N> atan2(const Dual<T, N>& y, const Dual<T, N>& x) {
  Dual<T, N> r;
  r.v = atan2(y.v, x.v);
  const T inv = T(1.0) / (x.v * x.v + y.v * y.v);
  for (int k = 0; k < N; ++k) r.d[k] = (x.v * y.d[k] - y.v * x.d[k]) * inv;
  return r;
}

}  // namespace flexmech_reference
