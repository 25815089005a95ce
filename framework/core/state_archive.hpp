#pragma once
// A component's complete state for checkpoint/restart, as named arrays. Components fill it in
// save_state and read it back in load_state; the checkpoint writer stores it in HDF5 unchanged,
// so a restart is bitwise.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "framework/core/errors.hpp"

namespace vb {

class StateArchive {
 public:
  void put(const std::string& key, std::vector<double> v) { reals_[key] = std::move(v); }
  void put(const std::string& key, std::vector<std::int64_t> v) { ints_[key] = std::move(v); }
  void put_real(const std::string& key, double v) { reals_[key] = {v}; }
  void put_int(const std::string& key, std::int64_t v) { ints_[key] = {v}; }

  const std::vector<double>& reals(const std::string& key) const { return find(reals_, key); }
  const std::vector<std::int64_t>& ints(const std::string& key) const { return find(ints_, key); }
  double real(const std::string& key) const { return one(reals(key), key); }
  std::int64_t integer(const std::string& key) const { return one(ints(key), key); }

  const std::map<std::string, std::vector<double>>& all_reals() const { return reals_; }
  const std::map<std::string, std::vector<std::int64_t>>& all_ints() const { return ints_; }

 private:
  template <class M> static const typename M::mapped_type& find(const M& m, const std::string& k) {
    auto it = m.find(k);
    if (it == m.end()) throw RunError("checkpoint has no entry '" + k + "'");
    return it->second;
  }
  template <class V> static typename V::value_type one(const V& v, const std::string& k) {
    if (v.size() != 1) throw RunError("checkpoint entry '" + k + "' is not a single value");
    return v[0];
  }
  std::map<std::string, std::vector<double>> reals_;
  std::map<std::string, std::vector<std::int64_t>> ints_;
};

}  // namespace vb
