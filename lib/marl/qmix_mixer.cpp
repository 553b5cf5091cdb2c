#include "marl/qmix_mixer.hpp"

#include <cmath>
#include <stdexcept>

#include "nn/topology.hpp"

namespace marl::team {

namespace {

nn::NetworkDef hidden_relu(int units) {
  nn::NetworkDef def;
  if (units > 0) def.layers.push_back(nn::dense_entry(units, nn::Activation::Relu));
  return def;
}

template <class T>
T sign(T x) {
  return x > 0 ? T(1) : (x < 0 ? T(-1) : T(0));
}

}  // namespace

template <class T>
QMixer<T>::QMixer(Def def, int agents, int state_size)
    : def_(def), agents_(agents), state_size_(state_size) {
  if (def.embed < 1 || agents < 1 || state_size < 1) {
    throw std::invalid_argument("QMixer needs at least one agent, state entry and embedding unit");
  }
  const nn::Shape in{state_size, 1, 1};
  nets_[0] =
      std::make_unique<nn::Network<T>>(hidden_relu(def.hypernet_hidden), in, agents * def.embed);
  nets_[1] = std::make_unique<nn::Network<T>>(hidden_relu(0), in, def.embed);
  nets_[2] = std::make_unique<nn::Network<T>>(hidden_relu(def.hypernet_hidden), in, def.embed);
  nets_[3] = std::make_unique<nn::Network<T>>(hidden_relu(def.embed), in, 1);
}

template <class T>
long long QMixer<T>::num_params() const {
  long long total = 0;
  for (const auto& n : nets_) total += n->num_params();
  return total;
}

template <class T>
const nn::Matrix<T>& QMixer<T>::forward(nn::ConstRef<T> q, nn::ConstRef<T> s) {
  const Eigen::Index B = q.cols(), E = def_.embed, n = agents_;
  q_ = q;
  w1_ = nets_[0]->forward(s);  // column k: W1 (n x E), column-major
  b1_ = nets_[1]->forward(s);
  w2_ = nets_[2]->forward(s);
  v_ = nets_[3]->forward(s);
  pre_.resize(E, B);
  hidden_.resize(E, B);
  out_.resize(1, B);
  for (Eigen::Index k = 0; k < B; ++k) {
    const Eigen::Map<const nn::Matrix<T>> w1(w1_.col(k).data(), n, E);
    pre_.col(k) = w1.cwiseAbs().transpose() * q_.col(k) + b1_.col(k);
    for (Eigen::Index j = 0; j < E; ++j) {
      const T x = pre_(j, k);
      hidden_(j, k) = x > 0 ? x : std::expm1(x);  // ELU, alpha 1
    }
    out_(0, k) = hidden_.col(k).dot(w2_.col(k).cwiseAbs()) + v_(0, k);
  }
  return out_;
}

template <class T>
const nn::Matrix<T>& QMixer<T>::backward(nn::ConstRef<T> g) {
  const Eigen::Index B = q_.cols(), E = def_.embed, n = agents_;
  dw1_.resize(n * E, B);
  db1_.resize(E, B);
  dw2_.resize(E, B);
  dv_ = g;
  dq_.resize(n, B);
  for (Eigen::Index k = 0; k < B; ++k) {
    const T gk = g(0, k);
    for (Eigen::Index j = 0; j < E; ++j) {
      const T raw = w2_(j, k);
      dw2_(j, k) = gk * hidden_(j, k) * sign(raw);
      const T x = pre_(j, k);
      db1_(j, k) = gk * std::abs(raw) * (x > 0 ? T(1) : std::exp(x));
    }
    const Eigen::Map<const nn::Matrix<T>> w1(w1_.col(k).data(), n, E);
    Eigen::Map<nn::Matrix<T>> dw1(dw1_.col(k).data(), n, E);
    dq_.col(k) = w1.cwiseAbs() * db1_.col(k);
    dw1 = (q_.col(k) * db1_.col(k).transpose()).cwiseProduct(w1.unaryExpr([](T w) {
      return sign(w);
    }));
  }
  nets_[0]->backward(dw1_);
  nets_[1]->backward(db1_);
  nets_[2]->backward(dw2_);
  nets_[3]->backward(dv_);
  return dq_;
}

template <class T>
void QMixer<T>::initialize(Rng& rng) {
  for (auto& n : nets_) n->initialize(rng);
}

template <class T>
void QMixer<T>::zero_grad() {
  for (auto& n : nets_) n->zero_grad();
}

template <class T>
void QMixer<T>::copy_params_from(const QMixer& other) {
  for (std::size_t k = 0; k < nets_.size(); ++k) nets_[k]->copy_params_from(*other.nets_[k]);
}

template <class T>
void QMixer<T>::soft_update_from(const QMixer& other, T tau) {
  for (std::size_t k = 0; k < nets_.size(); ++k) nets_[k]->soft_update_from(*other.nets_[k], tau);
}

template class QMixer<float>;
template class QMixer<double>;

}  // namespace marl::team
