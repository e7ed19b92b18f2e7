#include "engine/sph/particles.hpp"

namespace magchain::sph {

void Particles::resize(std::size_t n) {
  for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &ax, &ay, &az, &d, &p, &bx, &by, &bz})
    v->assign(n, 0.0);
  id.resize(n);
  bead.assign(n, -1);
  for (std::size_t i = 0; i < n; ++i) id[i] = static_cast<std::int32_t>(i);
}

namespace {
template <class T>
void apply(std::vector<T>& v, const std::vector<std::int32_t>& order, std::vector<T>& tmp) {
  tmp.resize(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) tmp[k] = v[order[k]];
  v.swap(tmp);
}
}  // namespace

void Particles::permute(const std::vector<std::int32_t>& order) {
  std::vector<double> tmp;
  for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &ax, &ay, &az, &d, &p, &bx, &by, &bz})
    apply(*v, order, tmp);
  std::vector<std::int32_t> itmp;
  apply(id, order, itmp);
  apply(bead, order, itmp);
}

}  // namespace magchain::sph
