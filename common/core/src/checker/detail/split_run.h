// Long segments shared with idle workers (issue 32, item 3): one segment's bisection queue
// split by time over threads while it runs. Used by the path driver (dynamic_checker.cc) for a
// one-segment path whose CheckControl names idle workers: CheckerPool's, or the threads of
// CheckSegmentOnThreads.
//
// Why the split is sound. The queue of Fig. 2 (Fig. 15 for the refined search) is a set of
// independent entries, each a sub-interval of the segment and a pair; every stretch of a pair
// not covered by one of its entries is certified, whatever order the entries are worked in
// (II-C's priority only decides which is tried first). Entries may therefore be worked on
// several threads at once: who pops an entry changes, not what popping it certifies. A piece is
// a stretch [a, b] of the segment between two points of the grid of multiples of 1/parts
// (parts a power of two) with its own copy of the segment's bounds, the entries inside [a, b]
// and the part of the tree arena they reach. To cut a piece at a grid point m, the entries
// straddling m are worked first: bisection intervals are dyadic, so an entry no longer than
// 1/parts never straddles a multiple of 1/parts, and halving the others ends; each half falls
// on one side. So each entry lives in exactly one piece: none is dropped, none is worked twice.
// A piece ends free (its queue emptied: all of [a, b] certified for every pair), colliding (a
// contact: the other pieces stop, and the earliest contact found is the witness), or stuck / out
// of budget (the segment stays undecided). At the end the pieces' queues and arenas are merged
// back into the segment's one state, which then holds what the single-threaded search would
// hold had it popped the same entries: the free prefix, the partial-queue cache and a resumption
// see one queue again. No rounding enters: cut points are exact multiples of a power of two
// (the grid), entries are moved, not recomputed.
#pragma once

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include "adcc/base/errors.h"
#include "adcc/checker/dynamic_checker.h"
#include "adcc/checker/idle_workers.h"
#include "adcc/checker/segment_state.h"
#include "checker/detail/path_queue.h"

namespace adcc::internal {

// Moves the top entry of `heap` into `aside` unless `keep(entry)`, and says so.
template <typename Entry, typename Keep>
bool SetAsideUnless(std::vector<Entry>& heap, std::vector<Entry>& aside, Keep keep) {
  if (heap.empty() || keep(heap.front())) return false;
  std::pop_heap(heap.begin(), heap.end());
  aside.push_back(heap.back());
  heap.pop_back();
  return true;
}

// Moves the entries of `from` that start at or after `mid` into `to` (both heaps afterwards).
template <typename Entry>
void SplitAt(std::vector<Entry>& from, std::vector<Entry>& to, double mid) {
  const auto cut = std::partition(from.begin(), from.end(), [&](const Entry& e) { return e.t1 < mid; });
  to.assign(cut, from.end());
  from.erase(cut, from.end());
  std::make_heap(from.begin(), from.end());
  std::make_heap(to.begin(), to.end());
}

// Puts `aside` back into `heap` (a piece that ended while its spanning entries were worked
// keeps every uncertified entry: the free prefix and the cache must see them).
template <typename Entry>
void Restore(std::vector<Entry>& heap, std::vector<Entry>& aside) {
  heap.insert(heap.end(), aside.begin(), aside.end());
  std::make_heap(heap.begin(), heap.end());
  aside.clear();
}

// Runs work(i, ws) for every i in [0, n), on this thread (workspace `ws`) and, when one is
// idle, on a lent worker with its own workspace: the seeds of a segment's two endpoints (Fig. 2
// needs both before the first pop, and they are independent). Returns when all n are done;
// rethrows the first throw. A helper that starts late finds nothing left and touches nothing
// of the caller's.
template <typename Work>
void ShareIndices(size_t n, IdleWorkers* helpers, CheckerWorkspace& ws, Work work) {
  if (helpers == nullptr || n < 2 || !helpers->Available()) {  // nobody to share with: no shared state
    for (size_t i = 0; i < n; ++i) work(i, ws);
    return;
  }
  struct Shared {
    size_t n;
    std::function<void(size_t, CheckerWorkspace&)> work;
    std::atomic<size_t> next{0};
    std::mutex mutex;
    std::condition_variable done_cv;
    size_t done = 0;
    std::exception_ptr error;
    void Run(CheckerWorkspace& w) {
      for (size_t i; (i = next.fetch_add(1)) < n;) {
        std::exception_ptr e;
        try {
          work(i, w);
        } catch (...) {
          e = std::current_exception();
          w = CheckerWorkspace();  // its state is unknown after a throw: start afresh
        }
        {
          std::lock_guard<std::mutex> lock(mutex);
          if (e && !error) error = e;
          ++done;
        }
        done_cv.notify_all();
      }
    }
  };
  auto shared = std::make_shared<Shared>();
  shared->n = n;
  shared->work = [&work](size_t i, CheckerWorkspace& w) { work(i, w); };
  helpers->Lend([shared](CheckerWorkspace& w) { shared->Run(w); });
  shared->Run(ws);
  std::unique_lock<std::mutex> lock(shared->mutex);
  shared->done_cv.wait(lock, [&] { return shared->done == n; });
  if (shared->error) std::rethrow_exception(shared->error);
}

template <typename Search>
class SplitRun : public std::enable_shared_from_this<SplitRun<Search>> {
 public:
  using Clock = std::chrono::steady_clock;

  /// `spent_bv`: BV tests the query spent before the run (the budget counts every piece's).
  SplitRun(const CompiledScene& scene, const CheckOptions& o, const CheckControl& control, Clock::time_point t0,
           uint64_t spent_bv)
      : scene_(scene), o_(o), control_(control), helpers_(control.idle_workers), t0_(t0), spent_bv_(spent_bv) {
    control_.sibling_decided = &decided_;
    int parts = 1;
    while (parts < control.split_parts && parts < 1024) parts *= 2;  // dyadic pieces
    shortest_ = 1.0 / parts;
  }

  /// Works the started segment of `search` (state `st`, queue open) to its end on this thread
  /// (workspace `ws`, the one `search` uses) and on the helpers lent meanwhile. Returns how it
  /// ended (colliding = 0 on a contact); `st` then holds the merged queue (and, on a contact,
  /// the earliest witness found), `search.work` every piece's work. Rethrows a helper's throw.
  PathRun Run(Search& search, SegmentState& st, CheckerWorkspace& ws) {
    Piece* root;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      pieces_.push_back(Piece{&st, nullptr, 0.0, 1.0, 0, -1});
      root = &pieces_.back();
      ++busy_;
    }
    try {
      Work(*root, search);
    } catch (...) {
      Fail(std::current_exception());
    }
    Release();
    Join(ws);  // every piece is idle from here on: the merge below has the states to itself
    search.work += helped_;
    if (error_) std::rethrow_exception(error_);
    Merge();
    PathRun run;
    if (hit_) {
      run.colliding = 0;
      st.verdict = Verdict::kColliding;
      st.witness = *hit_;
    } else {
      run.stuck = end_.stuck;
      run.stopped = end_.stopped;
      run.out_of_budget = end_.out_of_budget;
    }
    return run;
  }

  /// Pieces made by halving (0: the segment ran on one thread).
  size_t splits() const { return pieces_.size() - 1; }

 private:
  static constexpr uint64_t kChunk = 64;      // pops between looks at the budgets and stop requests
  static constexpr size_t kMinEntries = 8;   // a piece with fewer entries is not split

  struct Piece {
    SegmentState* st;                   // the segment's own state for the first piece
    std::unique_ptr<SegmentState> own;  // the others' copies
    double a, b;                        // the stretch, dyadic
    int index;                          // in pieces_
    int parent;                         // the piece it was split from (-1: the first)
  };

  // A helper's share: pieces no one holds, until none is left or the lender has other work
  // waiting (queued items go first: the piece goes back, and its lender works it).
  void Help(CheckerWorkspace& ws) {
    ws.ClearPoses();  // its cached poses are another query's (keys are segment 0, t)
    for (;;) {
      if (helpers_ != nullptr && helpers_->WorkWaiting()) return;
      Piece* piece = Take();
      if (piece == nullptr) return;
      if (!WorkOther(*piece, ws, true)) {
        ws = CheckerWorkspace();  // its state is unknown after a throw: start afresh
        return;
      }
    }
  }

  // The lending thread once its own piece is done: works the pieces no helper took, and waits
  // for those a helper holds (counted as waiting meanwhile, so that they split for it).
  void Join(CheckerWorkspace& ws) {
    for (;;) {
      Piece* piece = nullptr;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        waiting_.fetch_add(1, std::memory_order_relaxed);
        wake_.wait(lock, [&] { return busy_ == 0 || (!decided_.load() && !pending_.empty()); });  // decided_: the run is over
        waiting_.fetch_sub(1, std::memory_order_relaxed);
        if (decided_.load() || pending_.empty()) {
          if (busy_ == 0) return;
          continue;
        }
        piece = Pop();
      }
      WorkOther(*piece, ws, false);
    }
  }

  Piece* Take() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (decided_.load() || pending_.empty()) return nullptr;
    return Pop();
  }
  Piece* Pop() {  // under mutex_
    Piece* piece = &pieces_[pending_.back()];
    pending_.pop_back();
    pending_count_.store(pending_.size(), std::memory_order_relaxed);
    ++busy_;
    return piece;
  }
  void Release() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      --busy_;
    }
    wake_.notify_all();
  }

  // Works a piece taken from pending_; false if it threw. A helper (`yield`) hands the piece
  // back when its lender has other work waiting.
  bool WorkOther(Piece& piece, CheckerWorkspace& ws, bool yield) {
    bool ok = true;
    try {
      Search search(scene_, o_, ws, *piece.st, 0);
      Work(piece, search, yield);
      std::lock_guard<std::mutex> lock(mutex_);
      helped_ += search.work;
    } catch (...) {
      Fail(std::current_exception());
      ok = false;
    }
    Release();
    return ok;
  }

  // A piece's loop: the budgets and stop requests every kChunk pops; a split may follow any pop
  // (one pop of the refined search can cost tens of microseconds, and the look is a few
  // relaxed loads while no worker is idle).
  void Work(Piece& piece, Search& search, bool yield = false) {
    uint64_t counted = search.work.bv_tests;
    for (uint64_t k = 1;; ++k) {
      const StepStatus s = search.Step();
      if (s != StepStatus::kOpen) return End(s, *piece.st);
      if (k % kChunk == 0) {
        if (Stopping(search, counted)) return;
        if (yield && helpers_ != nullptr && helpers_->WorkWaiting()) return Yield(piece);
      }
      if (WantSplit(piece) && !Split(piece, search)) return;
    }
  }

  // The budgets and stop requests (a caller's cancel or deadline, or the run being over): true,
  // with the reason recorded, when the piece must stop.
  bool Stopping(const Search& search, uint64_t& counted) {
    spent_bv_ += search.work.bv_tests - counted;
    counted = search.work.bv_tests;
    const bool stopped = control_.stop_requested();
    const bool out_of_budget = BudgetSpent(o_, t0_, spent_bv_.load(std::memory_order_relaxed));
    if (stopped || out_of_budget) Stop(stopped, out_of_budget);
    return stopped || out_of_budget;
  }

  // A helper gives its piece back (its lender, waiting in Join, takes it).
  void Yield(const Piece& piece) {
    std::lock_guard<std::mutex> lock(mutex_);
    pending_.push_back(static_cast<size_t>(piece.index));
    pending_count_.store(pending_.size(), std::memory_order_relaxed);
  }

  bool WantSplit(const Piece& piece) const {
    if (piece.b - piece.a < 2 * shortest_) return false;  // no grid point inside
    // Too little left to share: a split costs a copy of the bounds and part of the arena, and a
    // helper's wake-up; a few dozen entries are worked in less (bench/results/pool_split.md).
    if (piece.st->queue_size() < kMinEntries) return false;
    if (waiting_.load(std::memory_order_relaxed) > 0 && pending_count_.load(std::memory_order_relaxed) == 0)
      return true;  // a thread of this run waits for a piece
    return helpers_ != nullptr && helpers_->Available() && Clock::now() - t0_ >= control_.split_after;
  }

  // Cuts `piece` in two at a grid point near the median of its entries (a balance of work by
  // entry count): the entries straddling the cut are worked first (bisection intervals are
  // dyadic and the cut is a multiple of `shortest_`, so this ends; their halves fall on either
  // side), then the entries past the cut move to a new piece with a copy of the bounds and of
  // the part of the tree arena they reach. False if the piece ended meanwhile.
  bool Split(Piece& piece, Search& search) {
    SegmentState& st = *piece.st;
    const double cut = CutPoint(st, piece);
    auto straddles = [cut](const auto& e) { return e.t1 < cut && cut < e.t2; };
    std::vector<QueueEntry> aside;
    std::vector<RefinedEntry> aside_refined;
    uint64_t counted = search.work.bv_tests;
    for (uint64_t k = 1; !st.queue_empty(); ++k) {
      if (SetAsideUnless(st.heap, aside, straddles) || SetAsideUnless(st.refined_heap, aside_refined, straddles))
        continue;
      const StepStatus s = search.Step();  // pops the straddling top entry
      const bool stopping = s == StepStatus::kOpen && k % kChunk == 0 && Stopping(search, counted);
      if (s == StepStatus::kColliding || s == StepStatus::kStuck || stopping) {
        Restore(st.heap, aside);
        Restore(st.refined_heap, aside_refined);
        End(s, st);
        return false;
      }
    }
    spent_bv_ += search.work.bv_tests - counted;
    std::vector<QueueEntry> right_heap;
    std::vector<RefinedEntry> right_refined;
    SplitAt(aside, right_heap, cut);
    SplitAt(aside_refined, right_refined, cut);
    st.heap = std::move(aside);
    st.refined_heap = std::move(aside_refined);
    if (right_heap.empty() && right_refined.empty()) {
      piece.b = cut;  // past the cut all is certified already: nothing to hand over
      return !st.queue_empty();
    }
    auto right = CopyBounds(st);
    right->heap = std::move(right_heap);
    right->refined_heap = std::move(right_refined);
    CompactArena(st, *right);
    bool lend;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      SegmentState* own = right.get();
      pieces_.push_back(Piece{own, std::move(right), cut, piece.b, static_cast<int>(pieces_.size()), piece.index});
      pending_.push_back(pieces_.size() - 1);
      pending_count_.store(pending_.size(), std::memory_order_relaxed);
      lend = waiting_.load(std::memory_order_relaxed) == 0;
    }
    piece.b = cut;
    if (lend && helpers_ != nullptr) {
      helpers_->Lend([self = this->shared_from_this()](CheckerWorkspace& ws) { self->Help(ws); });
    } else {
      wake_.notify_all();
    }
    return !st.queue_empty();
  }

  // The grid point (a multiple of shortest_, strictly inside the piece) nearest the median of
  // the entries' midpoints.
  double CutPoint(const SegmentState& st, const Piece& piece) const {
    std::vector<double> mids;
    mids.reserve(st.queue_size());
    for (const QueueEntry& e : st.heap) mids.push_back(0.5 * (e.t1 + e.t2));
    for (const RefinedEntry& e : st.refined_heap) mids.push_back(0.5 * (e.t1 + e.t2));
    double median = 0.5 * (piece.a + piece.b);
    if (!mids.empty()) {
      std::nth_element(mids.begin(), mids.begin() + static_cast<std::ptrdiff_t>(mids.size() / 2), mids.end());
      median = mids[mids.size() / 2];
    }
    const double cut = std::round(median / shortest_) * shortest_;  // exact: shortest_ is a power of 2
    return std::clamp(cut, piece.a + shortest_, piece.b - shortest_);
  }

  // The segment's state without its queue and arena (bounds, endpoints, verdict).
  static std::unique_ptr<SegmentState> CopyBounds(SegmentState& st) {
    std::vector<QueueEntry> heap = std::move(st.heap);
    std::vector<RefinedEntry> refined = std::move(st.refined_heap);
    std::vector<GreedyTree::Node> nodes = std::move(st.nodes);
    std::vector<double> along = std::move(st.node_along);
    auto copy = std::make_unique<SegmentState>(st);
    st.heap = std::move(heap);
    st.refined_heap = std::move(refined);
    st.nodes = std::move(nodes);
    st.node_along = std::move(along);
    return copy;
  }

  // The nodes of `from`'s arena that `to`'s refined entries reach (their trees below the
  // entries' nodes), copied in their order - a node's two children stay side by side - with the
  // entries' and children's indices moved to the copy.
  static void CompactArena(const SegmentState& from, SegmentState& to) {
    if (to.refined_heap.empty()) return;
    std::vector<int32_t> index(from.nodes.size(), -1);  // 1 = reached; then the new index
    std::vector<int32_t> stack;
    for (const RefinedEntry& e : to.refined_heap) {
      stack.push_back(e.n1);
      stack.push_back(e.n2);
    }
    while (!stack.empty()) {
      const int32_t n = stack.back();
      stack.pop_back();
      if (index[static_cast<size_t>(n)] == 1) continue;
      index[static_cast<size_t>(n)] = 1;
      const int32_t c = from.nodes[static_cast<size_t>(n)].child;
      if (c >= 0) {
        stack.push_back(c);
        stack.push_back(c + 1);
      }
    }
    int32_t next = 0;
    for (int32_t& i : index) i = i == 1 ? next++ : -1;
    to.nodes.reserve(static_cast<size_t>(next));
    to.node_along.reserve(static_cast<size_t>(next));
    for (size_t n = 0; n < index.size(); ++n) {
      if (index[n] < 0) continue;
      GreedyTree::Node node = from.nodes[n];
      if (node.child >= 0) node.child = index[static_cast<size_t>(node.child)];
      to.nodes.push_back(node);
      to.node_along.push_back(from.node_along[n]);
    }
    for (RefinedEntry& e : to.refined_heap) {
      e.n1 = index[static_cast<size_t>(e.n1)];
      e.n2 = index[static_cast<size_t>(e.n2)];
    }
  }

  void End(StepStatus s, const SegmentState& st) {
    if (s == StepStatus::kFree || s == StepStatus::kOpen) return;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (s == StepStatus::kColliding) {
        if (!hit_ || st.witness.t < hit_->t) hit_ = st.witness;
        decided_.store(true);
      } else if (!decided_.load()) {
        // Floating-point resolution: the segment stays undecided, as on one thread, where the
        // search ends here (the others stop; one may still report a contact first).
        end_.stuck = true;
        decided_.store(true);
      }
    }
    wake_.notify_all();
  }
  void Stop(bool stopped, bool out_of_budget) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (decided_.load()) return;  // the run is over already (a contact, resolution): not a stop
      end_.stopped = end_.stopped || stopped;
      end_.out_of_budget = end_.out_of_budget || out_of_budget;
      decided_.store(true);  // the other pieces stop too, and no piece is handed out any more
    }
    wake_.notify_all();
  }
  void Fail(std::exception_ptr e) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!error_) error_ = e;
      decided_.store(true);
    }
    wake_.notify_all();
  }

  // Every piece's queue back into its parent's, latest first (a piece's own pieces are merged
  // into it before it goes into its parent). A piece's arena (CompactArena) is appended to its
  // parent's, and its entries' nodes and its nodes' children move with it.
  void Merge() {
    for (size_t i = pieces_.size(); i-- > 1;) {
      Piece& child = pieces_[i];
      SegmentState& from = *child.st;
      SegmentState& to = *pieces_[static_cast<size_t>(child.parent)].st;
      const auto offset = static_cast<int32_t>(to.nodes.size());
      for (size_t n = 0; n < from.nodes.size(); ++n) {
        GreedyTree::Node node = from.nodes[n];
        if (node.child >= 0) node.child += offset;
        to.nodes.push_back(node);
        to.node_along.push_back(from.node_along[n]);
      }
      for (RefinedEntry e : from.refined_heap) {
        e.n1 += offset;
        e.n2 += offset;
        // Both trees of an entry stand for the same BV pair (Fig. 15): what a wrong index would
        // break first. Cheap next to the run (one look per entry), so kept in release builds.
        ADCC_DEMAND(e.n1 >= 0 && e.n2 >= 0 && static_cast<size_t>(std::max(e.n1, e.n2)) < to.nodes.size() &&
                    to.nodes[e.n1].i == to.nodes[e.n2].i && to.nodes[e.n1].j == to.nodes[e.n2].j);
        to.refined_heap.push_back(e);
      }
      to.heap.insert(to.heap.end(), from.heap.begin(), from.heap.end());
      std::make_heap(to.heap.begin(), to.heap.end());
      std::make_heap(to.refined_heap.begin(), to.refined_heap.end());
      child.own.reset();
    }
  }

  const CompiledScene& scene_;
  const CheckOptions o_;
  CheckControl control_;  // the caller's, with sibling_decided = decided_
  IdleWorkers* helpers_;
  const Clock::time_point t0_;
  double shortest_ = 1.0 / 64;  // pieces are not halved below this

  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<Piece> pieces_;     // grows under mutex_; a piece's fields belong to its holder
  std::vector<size_t> pending_;  // pieces no one holds
  size_t busy_ = 0;              // pieces held
  std::atomic<size_t> pending_count_{0};
  std::atomic<int> waiting_{0};  // threads of this run waiting for a piece
  std::atomic<bool> decided_{false};  // the run is over: a contact, resolution, a stop, the budget, a throw
  std::atomic<uint64_t> spent_bv_;
  std::optional<Witness> hit_;  // the earliest contact found
  PathRun end_;                 // why a piece stopped undecided
  std::exception_ptr error_;
  CheckStats helped_;  // work of the pieces after the first
};

}  // namespace adcc::internal
