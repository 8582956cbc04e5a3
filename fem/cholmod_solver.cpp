// The direct solver: CHOLMOD's supernodal Cholesky. The only file that includes CHOLMOD.
#include <cholmod.h>
#include <omp.h>

#include <algorithm>
#include <memory>
#include <mutex>
#include <numeric>
#include <stdexcept>
#include <string>

#include "fem/linear_solver.hpp"

namespace orthocast::fem {

namespace {

// A CHOLMOD view of the lower triangle (no copy; CHOLMOD only reads it).
cholmod_sparse view_of(const SymmetricSparseMatrix& K) {
  cholmod_sparse A{};
  A.nrow = A.ncol = static_cast<std::size_t>(K.size);
  A.nzmax = K.value.size();
  A.p = const_cast<int*>(K.column_start.data());
  A.i = const_cast<int*>(K.row_index.data());
  A.x = const_cast<double*>(K.value.data());
  A.stype = -1;  // symmetric, lower triangle stored
  A.itype = CHOLMOD_INT;
  A.xtype = CHOLMOD_REAL;
  A.dtype = CHOLMOD_DOUBLE;
  A.sorted = 1;
  A.packed = 1;
  return A;
}

// A fill-reducing order of K's leading n1 unknowns by METIS nested dissection of the graph of K's nodes,
// not of its unknowns. Why: an element node's unknowns (its three displacement components) have the same
// neighbours, so the node graph gives the same fill with a ninth of the edges; on the unknowns METIS took
// most of CHOLMOD's analysis (~20 s of the bundled cast's 1 M-unknown factorization, whose numeric part is
// ~45 s). The nodes are found from the pattern - consecutive columns whose rows below them are the same - so
// any numbering works: a wrong grouping costs fill, never correctness (every order factors the same K).
// Empty when METIS is not available or fails: CHOLMOD's own analysis then chooses.
std::vector<int> node_graph_order(const SymmetricSparseMatrix& K, int n1, cholmod_common& common) {
  const auto rows_below = [&](int c) {  // column c's rows after its diagonal, within the leading block
    const int* begin = K.row_index.data() + K.column_start[c] + 1;
    const int* end = K.row_index.data() + K.column_start[c + 1];
    return std::pair{begin, std::lower_bound(begin, end, n1)};
  };
  // group_of[c]: the node of column c; first_column[g]: node g's first column (a sentinel at the end).
  std::vector<int> group_of(static_cast<std::size_t>(n1)), first_column;
  for (int c = 0; c < n1; ++c) {
    bool same_node = false;
    if (c > 0) {
      const auto [b0, e0] = rows_below(c - 1);
      const auto [b1, e1] = rows_below(c);
      same_node = b0 != e0 && *b0 == c && std::equal(b0 + 1, e0, b1, e1);
    }
    if (!same_node) first_column.push_back(c);
    group_of[static_cast<std::size_t>(c)] = static_cast<int>(first_column.size()) - 1;
  }
  const int nodes = static_cast<int>(first_column.size());
  first_column.push_back(n1);
  // The node graph's lower triangle: node g's neighbours h > g, from its first column's rows.
  std::vector<int> start{0}, neighbour;
  neighbour.reserve(K.row_index.size() / 3);
  for (int g = 0; g < nodes; ++g) {
    const auto [begin, end] = rows_below(first_column[static_cast<std::size_t>(g)]);
    int last = g;
    for (const int* r = begin; r != end; ++r) {
      const int h = group_of[static_cast<std::size_t>(*r)];
      if (h != last) neighbour.push_back(last = h);
    }
    start.push_back(static_cast<int>(neighbour.size()));
  }
  cholmod_sparse graph{};
  graph.nrow = graph.ncol = static_cast<std::size_t>(nodes);
  graph.nzmax = neighbour.size();
  graph.p = start.data();
  graph.i = neighbour.data();
  graph.stype = -1;
  graph.itype = CHOLMOD_INT;
  graph.xtype = CHOLMOD_PATTERN;
  graph.dtype = CHOLMOD_DOUBLE;
  graph.sorted = 1;
  graph.packed = 1;
  std::vector<int> node_order(static_cast<std::size_t>(nodes));
  if (!cholmod_metis(&graph, nullptr, 0, 1, node_order.data(), &common) || common.status != CHOLMOD_OK) {
    common.status = CHOLMOD_OK;
    return {};
  }
  std::vector<int> order;
  order.reserve(static_cast<std::size_t>(K.size));
  for (const int g : node_order)
    for (int c = first_column[static_cast<std::size_t>(g)]; c < first_column[static_cast<std::size_t>(g) + 1];
         ++c)
      order.push_back(c);
  return order;
}

// CHOLMOD's supernodal factorization opens an OpenMP region per supernode for its scatter and copy loops,
// with num_threads fixed at build time (CHOLMOD_OMP_NUM_THREADS, 4 by cholmod_core.h), so on a small machine
// each of thousands of tiny regions wakes and parks an oversubscribed team: ~0.5 M futex calls for an 80
// k-unknown patch, 10-30 % of the factorization's wall time. Its dense work is the BLAS's, which has its own
// threads; so while a factorization runs, OpenMP regions run inactive (max-active-levels 0: one thread, no
// team). The level is a process-wide setting, hence the count of factorizations in flight: the first in sets
// it, the last out restores it.
class SerialOpenMp {
 public:
  SerialOpenMp() {
    State& s = state();
    const std::lock_guard<std::mutex> lock(s.mutex);
    if (s.active++ == 0) {
      s.saved_levels = omp_get_max_active_levels();
      omp_set_max_active_levels(0);
    }
  }
  ~SerialOpenMp() {
    State& s = state();
    const std::lock_guard<std::mutex> lock(s.mutex);
    if (--s.active == 0) omp_set_max_active_levels(s.saved_levels);
  }
  SerialOpenMp(const SerialOpenMp&) = delete;
  SerialOpenMp& operator=(const SerialOpenMp&) = delete;

 private:
  struct State {
    std::mutex mutex;
    int active = 0;        // factorizations in flight
    int saved_levels = 1;  // the level before the first of them
  };
  static State& state() {
    static State s;
    return s;
  }
};

class CholmodSolver final : public LinearSolver {
 public:
  CholmodSolver() {
    cholmod_start(&common_);
    common_.print = 0;  // its errors are reported below, in one line
    common_.supernodal = CHOLMOD_SUPERNODAL;
  }
  ~CholmodSolver() override {
    if (factor_) cholmod_free_factor(&factor_, &common_);
    cholmod_finish(&common_);
  }
  CholmodSolver(const CholmodSolver&) = delete;
  CholmodSolver& operator=(const CholmodSolver&) = delete;

  std::string name() const override { return "CHOLMOD supernodal LLT"; }

  void factorize(const SymmetricSparseMatrix& K, int trailing) override {
    if (trailing < 0 || trailing > K.size) throw std::invalid_argument("trailing block out of range");
    if (factor_) cholmod_free_factor(&factor_, &common_);
    size_ = K.size;
    trailing_ = trailing;
    cholmod_sparse A = view_of(K);
    // A fill-reducing order of the leading block, the trailing unknowns after it as given; no postorder then,
    // which could move a trailing unknown before a leading one.
    const int n1 = K.size - trailing;
    std::vector<int> order =
        n1 >= kNodeGraphOrderFrom ? node_graph_order(K, n1, common_) : std::vector<int>{};
    if (order.empty() && trailing == 0) {
      factor_ = cholmod_analyze(&A, &common_);  // CHOLMOD's own choice (AMD, else METIS on the unknowns)
    } else {
      if (order.empty() && n1 > 0) {
        SymmetricSparseMatrix B = K.leading_block(n1);
        cholmod_sparse A1 = view_of(B);
        cholmod_factor* symbolic = cholmod_analyze(&A1, &common_);
        check_analysis(K.size);
        const int* perm = static_cast<const int*>(symbolic->Perm);
        order.assign(perm, perm + n1);
        cholmod_free_factor(&symbolic, &common_);
      }
      for (int k = n1; k < K.size; ++k) order.push_back(k);
      const int saved_methods = common_.nmethods, saved_ordering = common_.method[0].ordering;
      const int saved_postorder = common_.postorder;
      common_.nmethods = 1;
      common_.method[0].ordering = CHOLMOD_GIVEN;
      common_.postorder = trailing == 0;
      factor_ = cholmod_analyze_p(&A, order.data(), nullptr, 0, &common_);
      common_.nmethods = saved_methods;
      common_.method[0].ordering = saved_ordering;
      common_.postorder = saved_postorder;
      check_analysis(K.size);
      const int* perm = static_cast<const int*>(factor_->Perm);
      for (int k = n1; k < K.size; ++k)
        if (perm[k] != k) throw std::logic_error("CHOLMOD moved a trailing unknown of the given order");
    }
    check_analysis(K.size);
    {
      const SerialOpenMp serial;  // CHOLMOD's own OpenMP loops (see SerialOpenMp)
      cholmod_factorize(&A, factor_, &common_);
    }
    const bool not_positive = common_.status == CHOLMOD_NOT_POSDEF || factor_->minor < factor_->n;
    if (not_positive || common_.status != CHOLMOD_OK) {
      const SystemTooLarge large = too_large(K.size);
      cholmod_free_factor(&factor_, &common_);  // no partial factor for a later solve()
      size_ = trailing_ = 0;
      if (not_positive)
        throw std::invalid_argument(
            "too few constraints or a disconnected mesh: the stiffness matrix is not positive "
            "definite; fix every separate piece of the solid");
      throw large;
    }
  }

  Eigen::VectorXd solve(const Eigen::VectorXd& rhs, int held) const override {
    if (!factor_ || rhs.size() != size_ || held < 0 || held > trailing_)
      throw std::invalid_argument("solve() before factorize(), or a right-hand side of the wrong size");
    Eigen::VectorXd b = rhs;
    cholmod_dense B{};
    B.nrow = B.d = B.nzmax = static_cast<std::size_t>(size_);
    B.ncol = 1;
    B.x = b.data();
    B.xtype = CHOLMOD_REAL;
    B.dtype = CHOLMOD_DOUBLE;
    // Each step's result is owned (freed on every path, an exception included).
    struct FreeDense {
      cholmod_common* common;
      void operator()(cholmod_dense* d) const { cholmod_free_dense(&d, common); }
    };
    using Dense = std::unique_ptr<cholmod_dense, FreeDense>;
    auto apply = [&](int system, cholmod_dense* x) {
      Dense y(cholmod_solve(system, factor_, x, &common_), FreeDense{&common_});
      if (!y) throw std::runtime_error("CHOLMOD could not solve (out of memory)");
      return y;
    };
    Dense x(nullptr, FreeDense{&common_});
    if (held == 0) {
      x = apply(CHOLMOD_A, &B);
    } else {
      // P b, forward (L), the held unknowns' part zeroed, backward (Lᵀ), Pᵀ: with u_held = 0 the leading
      // equations are K₁₁ u₁ = b₁ and L₁₁ is K₁₁'s factor. The held unknowns are the last in P's order.
      Dense y = apply(CHOLMOD_L, apply(CHOLMOD_P, &B).get());
      double* yv = static_cast<double*>(y->x);
      std::fill(yv + (size_ - held), yv + size_, 0.0);
      x = apply(CHOLMOD_Pt, apply(CHOLMOD_Lt, y.get()).get());
    }
    return Eigen::Map<const Eigen::VectorXd>(static_cast<const double*>(x->x), size_);
  }

 private:
  // CHOLMOD's int interface refuses factors with more than 2^31 entries ("problem too large") and leaves no
  // factor: stop with the reason.
  void check_analysis(int size) const {
    if (common_.status != CHOLMOD_OK) throw too_large(size);
  }
  SystemTooLarge too_large(int size) const {
    return SystemTooLarge(
        "the system (" + std::to_string(size) + " free dofs) is too large for the direct solver " +
        (common_.status == CHOLMOD_OUT_OF_MEMORY ? "(out of memory)" : "(factor too large)") +
        "; use a larger mesh.max_edge_mm or coarser mesh.local sizes");
  }

  // Below this many unknowns CHOLMOD's own analysis (AMD, then METIS on the unknowns) takes under a second
  // and its order has a few per cent less fill than the node graph's (the search patch's 84 k, the shell's
  // 0.1 M).
  static constexpr int kNodeGraphOrderFrom = 200000;

  mutable cholmod_common common_{};  // CHOLMOD's workspace and statistics (solves write to it)
  cholmod_factor* factor_ = nullptr;
  int size_ = 0, trailing_ = 0;
};

}  // namespace

std::unique_ptr<LinearSolver> make_cholmod_solver() { return std::make_unique<CholmodSolver>(); }

std::string direct_solver_version() {
  return "CHOLMOD " + std::to_string(CHOLMOD_MAIN_VERSION) + "." + std::to_string(CHOLMOD_SUB_VERSION) + "." +
         std::to_string(CHOLMOD_SUBSUB_VERSION);
}

}  // namespace orthocast::fem
