#include "engine/core_loan.hpp"

#include <algorithm>
#include <atomic>

namespace magchain {
namespace {
std::atomic<int> lent{0};
}

int threads_for_pass(int threads) {
  return std::max(1, threads - lent.load(std::memory_order_relaxed));
}

CoreLoan::CoreLoan() { lent.fetch_add(1, std::memory_order_relaxed); }
CoreLoan::~CoreLoan() { lent.fetch_sub(1, std::memory_order_relaxed); }

}  // namespace magchain
