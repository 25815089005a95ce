#include "framework/analysis/analysis_provider.hpp"

#include <stdexcept>

#include "framework/core/errors.hpp"

namespace vb {
namespace {
std::unique_ptr<AnalysisProvider>& slot() {
  static std::unique_ptr<AnalysisProvider> provider;
  return provider;
}
}  // namespace

void register_analysis_provider(std::unique_ptr<AnalysisProvider> provider) {
  if (slot()) throw std::logic_error("register_analysis_provider: an analysis provider is registered already");
  slot() = std::move(provider);
}

const AnalysisProvider* find_analysis_provider() { return slot().get(); }

const AnalysisProvider& analysis_provider() {
  if (!slot()) throw ConfigError("no analysis is linked into this program (components/analysis registers it)");
  return *slot();
}

}  // namespace vb
