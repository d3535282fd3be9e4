// quadcheck oracle, internal: stage 1's sums (fast.hpp), the one spelling.
// No include guard and no includes, on purpose: fast.hpp includes this
// inside namespace quadcheck::oracle::detail (the scalar tiers: double and
// binary128), and stage1_simd.cpp includes it again inside each of
// Highway's per-target namespaces, where functions on SIMD vectors must be
// defined (a template defined outside them cannot call the target's
// intrinsics). Each copy is the same text, so the lanes hold the scalar's bits.
// The sums on values of type T (a number, or a vector of lanes: one
// quadric per lane, stage1_lanes below): c the ten coefficients a..j, o and
// dir the ray, all already in T; abs the magnitude. One spelling for the
// scalar tiers and the SIMD one, so the lanes hold the same bits.
template <typename T, typename Abs>
inline Stage1<T> stage1_of(const T* c, const T* o, const T* dir, T two, T four, Abs abs) {
  const T a = c[0], b = c[1], cc = c[2], d = c[3], e = c[4];
  const T f = c[5], g = c[6], h = c[7], i = c[8], j = c[9];
  const T px = o[0], py = o[1], pz = o[2];
  const T dx = dir[0], dy = dir[1], dz = dir[2];
  const T b2 = two * b, c2 = two * cc, f2 = two * f;
  Stage1<T> r;
  {
    const T t0 = (a * dx) * dx, t1 = (b2 * dx) * dy, t2 = (c2 * dx) * dz;
    const T t3 = (e * dy) * dy, t4 = (f2 * dy) * dz, t5 = (h * dz) * dz;
    r.A = ((((t0 + t1) + t2) + t3) + t4) + t5;
    r.MA = ((((abs(t0) + abs(t1)) + abs(t2)) + abs(t3)) + abs(t4)) + abs(t5);
  }
  {
    const T s0 = (a * px) * dx, s1 = b * (px * dy + dx * py), s2 = cc * (px * dz + dx * pz);
    const T s3 = d * dx, s4 = (e * py) * dy, s5 = f * (py * dz + dy * pz), s6 = g * dy;
    const T s7 = (h * pz) * dz, s8 = i * dz;
    r.B = two * ((((((((s0 + s1) + s2) + s3) + s4) + s5) + s6) + s7) + s8);
    r.MB = two * ((((((((abs(s0) + abs(s1)) + abs(s2)) + abs(s3)) + abs(s4)) + abs(s5)) + abs(s6)) +
                   abs(s7)) +
                  abs(s8));
  }
  {
    const T u0 = (a * px) * px, u1 = (b2 * px) * py, u2 = (c2 * px) * pz, u3 = (two * d) * px;
    const T u4 = (e * py) * py, u5 = (f2 * py) * pz, u6 = (two * g) * py, u7 = (h * pz) * pz;
    const T u8 = (two * i) * pz, u9 = j;
    r.C = ((((((((u0 + u1) + u2) + u3) + u4) + u5) + u6) + u7) + u8) + u9;
    r.MC = ((((((((abs(u0) + abs(u1)) + abs(u2)) + abs(u3)) + abs(u4)) + abs(u5)) + abs(u6)) + abs(u7)) +
            abs(u8)) +
           abs(u9);
  }
  r.D = r.B * r.B - (four * r.A) * r.C;
  r.X = r.MB * r.MB + (four * r.MA) * r.MC;
  return r;
}

