#include "engine/model/ligament.hpp"

#include <algorithm>
#include <cmath>

namespace tkasim {

double BlankevoortLaw::calcElasticForce(double e) const {
  if (e <= 0) return 0.0;
  if (e < transition_strain) return stiffness * e * e / (2 * transition_strain);
  return stiffness * (e - 0.5 * transition_strain);
}

double BlankevoortLaw::calcForce(double e, double edot) const {
  if (e <= 0) return 0.0;
  return calcElasticForce(e) + (edot > 0 ? damping * edot : 0.0);
}

double BlankevoortLaw::calcEnergy(double e, double L0) const {
  if (e <= 0) return 0.0;
  const double et = transition_strain;
  if (e < et) return L0 * stiffness * e * e * e / (6 * et);
  return L0 * stiffness * (0.5 * e * e - 0.5 * et * e + et * et / 6);
}

BundlePath calcBundlePath(const Vec3& O, const Vec3& I, const Vec3& C, double r) {
  BundlePath path;
  const Vec3 d = I - O;
  const double len = d.norm();
  path.length = len;
  path.dir_origin_W = len > 0 ? Vec3(d / len) : Vec3::Zero();
  path.dir_insertion_W = -path.dir_origin_W;
  if (r <= 0 || len == 0) return path;
  const double t = std::clamp((C - O).dot(d) / (len * len), 0.0, 1.0);
  if ((O + t * d - C).norm() >= r) return path;  // the segment misses the sphere
  const Vec3 o = O - C, i = I - C;
  const double dO = o.norm(), dI = i.norm();
  if (dO <= r || dI <= r) return path;  // an end inside the sphere: keep the straight line
  const Vec3 e1 = o / dO;
  Vec3 e2 = i - i.dot(e1) * e1;
  if (e2.norm() < 1e-12) return path;
  e2.normalize();
  const double gamma = std::atan2(i.dot(e2), i.dot(e1));
  const double bO = std::acos(r / dO), bI = std::acos(r / dI);
  const double arc = gamma - bO - bI;
  if (arc <= 0) return path;
  path.wrapped = true;
  path.tangent_origin_W = C + r * (std::cos(bO) * e1 + std::sin(bO) * e2);
  path.tangent_insertion_W = C + r * (std::cos(gamma - bI) * e1 + std::sin(gamma - bI) * e2);
  path.length = std::sqrt(dO * dO - r * r) + std::sqrt(dI * dI - r * r) + r * arc;
  path.dir_origin_W = (path.tangent_origin_W - O).normalized();
  path.dir_insertion_W = (path.tangent_insertion_W - I).normalized();
  return path;
}

}  // namespace tkasim
