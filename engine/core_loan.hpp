// Cores lent to other work of this process for a while (a live session's frame: its
// render, colouring and JPEG). Meanwhile the engine's parallel passes run on as many
// threads fewer (at least one), so the lender's thread has a core of its own instead of
// preempting one of the engine's, which would leave the other waiting at the end of the
// pass. Every pass gives the same bits on any number of threads, so a loan changes the
// engine's speed only, never its results.
#pragma once

namespace magchain {

// The threads a parallel pass asked to run on `threads` takes now.
int threads_for_pass(int threads);

// Lends one core for its lifetime (loans nest and add up).
class CoreLoan {
 public:
  CoreLoan();
  ~CoreLoan();
  CoreLoan(const CoreLoan&) = delete;
  CoreLoan& operator=(const CoreLoan&) = delete;
};

}  // namespace magchain
