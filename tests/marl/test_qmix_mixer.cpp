// The QMIX mixer against finite differences, and its monotonicity (Rashid et al. 2018, eq. 5).
#include "marl/qmix_mixer.hpp"

#include <gtest/gtest.h>

namespace marl::team {
namespace {

using M = nn::Matrix<double>;

// L = sum_k c_k Q_tot_k, so dL/dQ_tot = c.
double loss(QMixer<double>& mixer, const M& q, const M& s, const M& c) {
  return (mixer.forward(q, s).array() * c.array()).sum();
}

TEST(QMixer, GradientsMatchFiniteDifferences) {
  const int n = 3, ds = 4, B = 5;
  QMixer<double> mixer({6, 8}, n, ds);
  Rng rng(7);
  mixer.initialize(rng);
  M q(n, B), s(ds, B), c(1, B);
  for (auto* m : {&q, &s, &c}) {
    for (Eigen::Index i = 0; i < m->size(); ++i) m->data()[i] = 2 * rng.uniform() - 1;
  }
  mixer.zero_grad();
  (void)mixer.forward(q, s);
  const M dq = mixer.backward(c);
  const double h = 1e-6;
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    M plus = q, minus = q;
    plus.data()[i] += h;
    minus.data()[i] -= h;
    const double numeric = (loss(mixer, plus, s, c) - loss(mixer, minus, s, c)) / (2 * h);
    EXPECT_NEAR(dq.data()[i], numeric, 1e-6 * std::max(1.0, std::abs(numeric))) << "dq " << i;
  }
  for (int k = 0; k < QMixer<double>::kNetworks; ++k) {
    auto& params = mixer.net(k).params();
    const nn::Vector<double> grads = mixer.net(k).grads();
    for (Eigen::Index p = 0; p < params.size(); ++p) {
      const double keep = params[p];
      params[p] = keep + h;
      const double up = loss(mixer, q, s, c);
      params[p] = keep - h;
      const double down = loss(mixer, q, s, c);
      params[p] = keep;
      const double numeric = (up - down) / (2 * h);
      EXPECT_NEAR(grads[p], numeric, 1e-6 * std::max(1.0, std::abs(numeric)))
          << "network " << k << " parameter " << p;
    }
  }
}

TEST(QMixer, IsMonotonicInEveryAgentsUtility) {
  const int n = 4, ds = 3, B = 200;
  QMixer<double> mixer({8, 16}, n, ds);
  Rng rng(1);
  mixer.initialize(rng);
  M q(n, B), s(ds, B);
  for (auto* m : {&q, &s}) {
    for (Eigen::Index i = 0; i < m->size(); ++i) m->data()[i] = 6 * rng.uniform() - 3;
  }
  (void)mixer.forward(q, s);
  const M dq = mixer.backward(M::Ones(1, B));
  EXPECT_GE(dq.minCoeff(), 0.0);
  // Raising one utility never lowers Q_tot.
  const M base = mixer.forward(q, s);
  M raised = q;
  raised.row(2).array() += 0.5;
  const M higher = mixer.forward(raised, s);
  EXPECT_GE((higher - base).minCoeff(), 0.0);
}

}  // namespace
}  // namespace marl::team
