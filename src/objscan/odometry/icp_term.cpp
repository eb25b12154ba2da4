// Projective point-to-plane ICP at one level (icp_term.h).
#include "objscan/odometry/icp_term.h"

#include <cmath>

#include "objscan/core/parallel.h"
#include "objscan/odometry/residuals.h"

namespace objscan::odometry {

namespace {

// kPosed: the model camera is not the reference camera (IcpModel::model_from_ref).
template <bool kPosed>
NormalEquations accumulate(const PyramidLevel& current, const IcpModel& model, const Pose& ref_from_cur,
                           const IcpGates& gates) {
  const Eigen::Matrix3f R = ref_from_cur.linear().cast<float>();
  const Eigen::Vector3f t = ref_from_cur.translation().cast<float>();
  const Eigen::Matrix3f Rm = model.model_from_ref.linear().cast<float>();
  const Eigen::Vector3f tm = model.model_from_ref.translation().cast<float>();
  const PinholeCamera& mc = model.camera;
  const float fx = float(mc.fx), fy = float(mc.fy), cx = float(mc.cx), cy = float(mc.cy);
  const int mw = mc.width, mh = mc.height;
  const float max_d2 = gates.max_distance_m * gates.max_distance_m;
  const int w = current.vertex.width();
  return parallel_reduce<NormalEquations>(
      0, current.vertex.height(),
      [&](std::ptrdiff_t y, NormalEquations& acc) {
        const Eigen::Vector3f* pv = current.vertex.row(static_cast<int>(y));
        const Eigen::Vector3f* pn = current.normal.row(static_cast<int>(y));
        RowAccumulator row;
        const int step = gates.checkerboard ? 2 : 1;
        for (int x = gates.checkerboard ? int(y & 1) : 0; x < w; x += step) {
          if (pn[x].z() == 0.0f && pn[x].x() == 0.0f && pn[x].y() == 0.0f) continue;
          ++acc.usable;
          const Eigen::Vector3f p_ref = R * pv[x] + t;
          // The point in the model camera (the reference camera unless posed).
          const Eigen::Vector3f p = kPosed ? Eigen::Vector3f(Rm * p_ref + tm) : p_ref;
          if (!(p.z() > 1e-6f)) continue;
          const float inv_z = 1.0f / p.z();
          // The nearest model pixel: floor(u + 0.5), a truncation once u + 0.5 >= 0.
          const float uf = fx * p.x() * inv_z + cx + 0.5f, vf = fy * p.y() * inv_z + cy + 0.5f;
          if (!(uf >= 0.0f && vf >= 0.0f && uf < static_cast<float>(mw) && vf < static_cast<float>(mh))) continue;
          const int u = static_cast<int>(uf), v = static_cast<int>(vf);
          const Eigen::Vector3f& q = (*model.vertex)(u, v);
          const Eigen::Vector3f& nq = (*model.normal)(u, v);
          if (q.z() <= 0.0f || nq.squaredNorm() < 0.5f) continue;
          ++acc.associated;
          const float r = icp_residual(p, q, nq);
          acc.agreeing += icp_agrees(r, p.z());
          if ((p - q).squaredNorm() > max_d2) continue;
          if constexpr (kPosed) {
            if ((Rm * (R * pn[x])).dot(nq) < gates.min_normal_cos) continue;
            row.add(icp_jacobian_in_model<float>(p_ref, nq, Rm), r, 1.0f);
          } else {
            if ((R * pn[x]).dot(nq) < gates.min_normal_cos) continue;
            row.add(icp_jacobian(p, nq), r, 1.0f);
          }
          ++acc.inliers;
        }
        row.flush(acc);
        acc.sum_r2 += row.sum_wr2;
      },
      4);
}

}  // namespace

NormalEquations accumulate_icp(const PyramidLevel& current, const IcpModel& model,
                               const Pose& ref_from_cur, const IcpGates& gates) {
  if (model.model_from_ref.matrix() == Eigen::Matrix4d::Identity()) return accumulate<false>(current, model, ref_from_cur, gates);
  return accumulate<true>(current, model, ref_from_cur, gates);
}

}  // namespace objscan::odometry
