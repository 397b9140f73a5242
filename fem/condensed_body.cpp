#include "fem/condensed_body.h"

#include <fmt/format.h>

#include <cholmod.h>
#include <dlfcn.h>

#include <Eigen/CholmodSupport>
#include <Eigen/SparseCore>
#include <algorithm>
#include <chrono>
#include <map>
#include <set>

#include "fem/ccx_runner.h"
#include "fem/condensed_contact.h"
#include "util/atomic_file.h"
#include "util/binary_image.h"
#include "util/error.h"

extern "C" {  // LAPACK / BLAS (OpenBLAS, as CHOLMOD's)
void dpotri_(const char* uplo, const int* n, double* a, const int* lda, int* info);
void dgemm_(const char* ta, const char* tb, const int* m, const int* n, const int* k, const double* alpha,
            const double* a, const int* lda, const double* b, const int* ldb, const double* beta, double* c,
            const int* ldc);
void dtrsm_(const char* side, const char* uplo, const char* ta, const char* diag, const int* m, const int* n,
            const double* alpha, const double* a, const int* lda, double* b, const int* ldb);
}

namespace gearval::fem {

namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// OpenBLAS (Debian's BLAS for CHOLMOD) would start a thread pool per call site; bodies are condensed
// two at a time on their own threads, so one BLAS thread each keeps the cores busy without
// oversubscription, and keeps the sums' order (the bits of the result) fixed.
void single_threaded_blas() {
  static const bool once = [] {
    using SetThreads = void (*)(int);
    if (auto f = reinterpret_cast<SetThreads>(::dlsym(RTLD_DEFAULT, "openblas_set_num_threads"))) f(1);
    return true;
  }();
  (void)once;
}

int index_in(const std::vector<int>& sorted, int node) {
  const auto it = std::lower_bound(sorted.begin(), sorted.end(), node);
  return it != sorted.end() && *it == node ? static_cast<int>(it - sorted.begin()) : -1;
}

// The body's deck (material, clamps; its stiffness stored, or a static step) and its ccx job.
BodyDeckSpec body_deck(const BodyCondensation& rq, const std::string& title, bool store_matrix) {
  BodyDeckSpec spec;
  spec.title = title;
  spec.plane = rq.plane;
  spec.thickness = rq.thickness;
  spec.youngs_modulus = rq.youngs_modulus;
  spec.poisson_ratio = rq.poisson_ratio;
  spec.body = rq.body;
  spec.clamps = rq.clamps;
  spec.store_matrix = store_matrix;
  return spec;
}

// Plane stress and strain on a linear mesh go to ccx as one layer of 3-D elements (no 2-D
// expansion inside ccx); returns the id offset of the back face, 0 for a 2-D deck.
int layer_offset(const meshing::Mesh& mesh, const BodyCondensation& rq, BodyDeckSpec& spec) {
  if (rq.plane == Plane::slab) return 0;
  for (const auto& e : mesh.elements)
    if (e.body == rq.body && e.type != meshing::ElementType::tri3 && e.type != meshing::ElementType::quad4) return 0;
  spec.layered = true;
  return static_cast<int>(mesh.nodes.size());
}
CcxJob body_job(const BodyCondensation& rq, const std::string& name, const std::filesystem::path& dir,
                std::string deck) {
  CcxJob job;
  job.name = name;
  job.dir = dir;
  job.deck = std::move(deck);
  job.threads = rq.threads;
  job.timeout_s = rq.timeout_s;
  job.keep_heap = rq.keep_heap;
  return job;
}

// The static step of a body job under `loads` (node -> force [N], zero forces skipped): the
// loaded nodes are watched, the clamped nodes' reactions printed; the job expects both blocks.
void add_static_step(const meshing::Mesh& mesh, const std::map<int, std::array<double, 2>>& loads,
                     BodyDeckSpec& spec, CcxJob& job) {
  for (const auto& [node, f] : loads) {
    if (f[0] == 0 && f[1] == 0) continue;
    spec.loads.push_back({node, f[0], f[1]});
    spec.displacement_nodes.push_back(node);
  }
  job.deck = write_body_deck(mesh, spec);
  job.expected = {{"displacements", "WATCH", 1.0, static_cast<int>(spec.displacement_nodes.size()), 3, true},
                  {"forces", "FIXED", 1.0, 1, 3, true}};
}

// ccx's static solution (the first step's blocks in `dat`) against the block's under `loads`; a
// layered deck's back-face reactions (ids + layer) are added to their twins'.
CcxAgreement agreement(const DatFile& dat, const CondensedBody& b, const std::map<int, std::array<double, 2>>& loads,
                       const CcxJob& job, int layer) {
  Eigen::VectorXd load = Eigen::VectorXd::Zero(b.compliance.cols());
  for (const auto& [node, f] : loads) {
    if (f[0] == 0 && f[1] == 0) continue;
    const int l = b.load_index(node);
    if (l < 0) throw InputError(fmt::format("{}: node {} carries no condensed load", job.name, node));
    load[2 * l] += f[0], load[2 * l + 1] += f[1];
  }
  CcxAgreement a;
  const Eigen::VectorXd u = b.compliance * load, internal = b.support * load;
  const DatBlock& U = *dat.find("displacements", "WATCH", 1.0);
  for (std::size_t i = 0; i < U.ids.size(); ++i) {
    const int k = b.interest_index(U.ids[i]);
    if (k < 0) continue;
    a.displacement_diff = std::max(a.displacement_diff, std::hypot(U.values[i][0] - u[2 * k], U.values[i][1] - u[2 * k + 1]));
    a.displacement_max = std::max(a.displacement_max, std::hypot(u[2 * k], u[2 * k + 1]));
  }
  // ccx's RF is the internal force K u, also at a clamped dof that carries a load (a mortar row's
  // slave node on the Hertz model's symmetry line): compared with K_cf u, clamped dofs only.
  std::map<std::array<int, 2>, double> rf;
  const DatBlock& RF = *dat.find("forces", "FIXED", 1.0);
  for (std::size_t i = 0; i < RF.ids.size(); ++i)
    for (int d = 0; d < 2; ++d) rf[{layer > 0 && RF.ids[i] > layer ? RF.ids[i] - layer : RF.ids[i], d + 1}] += RF.values[i][d];
  for (std::size_t k = 0; k < b.support_dofs.size(); ++k) {
    const auto it = rf.find(b.support_dofs[k]);
    if (it == rf.end())
      throw ToolError(fmt::format("ccx job '{}' printed no reaction at node {} (log: {})", job.name,
                                  b.support_dofs[k][0], (job.dir / "stdout.txt").string()));
    const double mine = internal[static_cast<Eigen::Index>(k)];
    a.support_diff = std::max(a.support_diff, std::abs(it->second - mine));
    a.support_max = std::max(a.support_max, std::abs(mine));
  }
  return a;
}

}  // namespace

int CondensedBody::interest_index(int node) const { return index_in(interest_nodes, node); }
int CondensedBody::load_index(int node) const { return index_in(load_nodes, node); }

CondensedBody condense_body(const meshing::Mesh& mesh, const BodyCondensation& rq) {
  CondensedBody out;
  out.body = rq.body;
  {
    std::set<int> load(rq.load_nodes.begin(), rq.load_nodes.end());
    std::set<int> interest(rq.interest_nodes.begin(), rq.interest_nodes.end());
    interest.insert(load.begin(), load.end());
    out.load_nodes.assign(load.begin(), load.end());
    out.interest_nodes.assign(interest.begin(), interest.end());
  }
  if (out.load_nodes.empty()) throw InputError(fmt::format("{}: no load nodes to condense onto", rq.name));

  // 1. ccx stores the stiffness (bore clamped in gearval, not in ccx); with the check, a clamped
  //    static solve under test loads comes first, in the same run.
  CcxJob job = body_job(rq, rq.name, rq.dir, "");
  BodyDeckSpec spec = body_deck(rq, rq.name + (rq.check ? ": static check, then the stiffness, unconstrained"
                                                        : ": stiffness, unconstrained"), true);
  const int layer = layer_offset(mesh, rq, spec);
  std::map<int, std::array<double, 2>> loads;
  if (rq.check) {
    for (std::size_t j = 0; j < out.load_nodes.size(); j += 16)
      loads[out.load_nodes[j]] = {100 * std::cos(0.7 * static_cast<double>(j)), 100 * std::sin(0.7 * static_cast<double>(j))};
    add_static_step(mesh, loads, spec, job);
  } else {
    job.deck = write_body_deck(mesh, spec);
  }
  const CcxRun run = run_ccx(job);
  out.ccx_s = run.wall_s;
  out.max_rss_kb = run.max_rss_kb;
  const auto sti = job.dir / "job.sti", dof = job.dir / "job.dof";
  std::error_code ec;
  // The mass matrix comes with MATRIXSTORAGE, the results file with the check's static step;
  // neither is read (the check reads job.dat).
  std::filesystem::remove(job.dir / "job.mas", ec);
  std::filesystem::remove(job.dir / "job.frd", ec);
  if (!std::filesystem::exists(sti, ec) || !std::filesystem::exists(dof, ec))
    throw ToolError(fmt::format("ccx job '{}' wrote no stiffness matrix (job.sti / job.dof) (log: {})", job.name,
                                (job.dir / "stdout.txt").string()));
  const auto t_read = Clock::now();
  StoredStiffness K = read_stored_stiffness(sti, dof, (job.dir / "job").string(), layer);
  // The matrix files are the largest in a work directory and are read once.
  std::filesystem::remove(sti, ec);

  // 2. Clamp: those rows leave the system and give the support forces K_cf u_f; the free rows
  //    form K_ff.
  std::map<int, std::array<bool, 2>> held;
  std::set<int> body_nodes;
  for (const auto& d : K.dofs) body_nodes.insert(d[0]);
  for (const auto& cl : rq.clamps)
    for (int id : mesh.node_sets.at(cl.set)) {
      if (!body_nodes.count(id)) continue;
      auto& h = held[id];
      h[0] = h[0] || cl.x, h[1] = h[1] || cl.y;
    }
  std::size_t expected = 0;
  for (const auto& [node, h] : held) expected += h[0] + h[1];
  std::map<std::array<int, 2>, int> free_row;
  std::vector<int> index(K.dofs.size(), -1);  // stored row -> free row, or -(1 + clamped row)
  int n = 0;
  for (std::size_t i = 0; i < K.dofs.size(); ++i) {
    const auto& d = K.dofs[i];
    auto h = held.find(d[0]);
    if (h != held.end() && d[1] <= 2 && h->second[d[1] - 1]) {
      index[i] = -1 - static_cast<int>(out.support_dofs.size());
      out.support_dofs.push_back(d);
    } else {
      free_row[d] = n;
      index[i] = n++;
    }
  }
  if (out.support_dofs.size() != expected || expected == 0)
    throw ToolError(fmt::format("ccx job '{}': job.dof holds {} of the {} clamped degrees of freedom (log: {})",
                                job.name, out.support_dofs.size(), expected, (job.dir / "stdout.txt").string()));
  for (int v : out.interest_nodes)
    if (!body_nodes.count(v))
      throw InputError(fmt::format("{}: contact node {} is not on the body", rq.name, v));
  out.free_dofs = n;
  std::vector<Eigen::Triplet<double>> ff, cf;
  for (const auto& t : K.upper) {
    const int i = index[t.row()], j = index[t.col()];
    if (i >= 0 && j >= 0) ff.emplace_back(std::min(i, j), std::max(i, j), t.value());
    else if (i < 0 && j >= 0) cf.emplace_back(-1 - i, j, t.value());
    else if (j < 0 && i >= 0) cf.emplace_back(-1 - j, i, t.value());
  }
  Eigen::SparseMatrix<double> Kff(n, n), Kcf(static_cast<Eigen::Index>(out.support_dofs.size()), n);
  Kff.setFromTriplets(ff.begin(), ff.end());
  Kcf.setFromTriplets(cf.begin(), cf.end());
  // Two bodies condense at once: what is no longer needed goes now.
  std::vector<Eigen::Triplet<double>>().swap(ff);
  std::vector<Eigen::Triplet<double>>().swap(cf);
  std::vector<Eigen::Triplet<double>>().swap(K.upper);
  out.read_s = since(t_read);

  // 3. Factorise once, with the kept dofs eliminated last (CHOLMOD's constrained AMD, supernodal
  //    Cholesky): first every x, y dof of the nodes of interest off the load nodes and every free
  //    dof coupled to a clamped one, then the load dofs. The trailing block L_kk of
  //    P K P' = L L' is the Cholesky factor of the Schur complement on the kept dofs,
  //    S = L_kk L_kk', and (K^-1)_kk = S^-1: the condensation is dense work on S alone; no solve
  //    ever runs over the whole body.
  const auto t_factor = Clock::now();
  single_threaded_blas();
  std::vector<int> kept_of(static_cast<std::size_t>(n), -1);  // free row -> constraint set (1 | 2)
  auto row_of = [&](int node, int d) {
    auto it = free_row.find({node, d});
    return it == free_row.end() ? -1 : it->second;
  };
  for (int v : out.load_nodes)
    for (int d = 1; d <= 2; ++d)
      if (const int row = row_of(v, d); row >= 0) kept_of[row] = 2;
  for (int v : out.interest_nodes)
    for (int d = 1; d <= 2; ++d)
      if (const int row = row_of(v, d); row >= 0 && kept_of[row] < 0) kept_of[row] = 1;
  for (int k = 0; k < Kcf.outerSize(); ++k)
    if (Kcf.col(k).nonZeros() > 0 && kept_of[k] < 0) kept_of[k] = 1;
  const int m = static_cast<int>(std::count_if(kept_of.begin(), kept_of.end(), [](int c) { return c > 0; }));
  const int nl = static_cast<int>(std::count(kept_of.begin(), kept_of.end(), 2));  // free load dofs
  const int n1 = m - nl;
  Eigen::MatrixXd Lkk;  // allocated once the factorisation's own workspace is gone
  std::vector<int> kept_at(static_cast<std::size_t>(m));  // trailing position -> free row
  {
    cholmod_common cm;
    cholmod_start(&cm);
    cm.supernodal = CHOLMOD_SUPERNODAL;
    cm.final_super = 1;
    cm.nmethods = 1;
    cm.method[0].ordering = CHOLMOD_GIVEN;
    cm.postorder = 0;  // a postorder could move kept dofs off the end
    Kff.makeCompressed();
    const Eigen::SparseMatrix<double>& Kc = Kff;
    cholmod_sparse A = Eigen::viewAsCholmod(Kc.selfadjointView<Eigen::Upper>());
    std::vector<int> member(static_cast<std::size_t>(n)), perm(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) member[i] = std::max(0, kept_of[i]);
    cholmod_factor* L = nullptr;
    auto fail = [&](const std::string& what) {
      if (L) cholmod_free_factor(&L, &cm);
      cholmod_finish(&cm);
      return ToolError(fmt::format("{}: {} (CHOLMOD status {}; ccx log: {})", rq.name, what, cm.status,
                                   (job.dir / "stdout.txt").string()));
    };
    if (!cholmod_camd(&A, nullptr, 0, member.data(), perm.data(), &cm)) throw fail("constrained ordering failed");
    L = cholmod_analyze_p(&A, perm.data(), nullptr, 0, &cm);
    if (!L) throw fail("symbolic factorisation failed");
    if (!cholmod_factorize(&A, L, &cm) || cm.status != CHOLMOD_OK || static_cast<int>(L->minor) != n)
      throw fail(fmt::format("the stiffness from ccx job '{}' is not positive definite", job.name));
    if (!L->is_super) throw fail("the factor is not supernodal");
    const int* P = static_cast<const int*>(L->Perm);
    for (int r = 0; r < m; ++r) {
      kept_at[r] = P[n - m + r];
      if (kept_of[kept_at[r]] != (r < n1 ? 1 : 2)) throw fail("the ordering did not put the kept dofs last");
    }
    // The trailing columns straight from the supernodes (supernode s holds columns
    // super[s] .. super[s+1]-1 over the rows s[pi[s]] .., column-major at px[s]), their lower
    // triangle packed by columns: the factor goes before the dense block is unpacked, so the two
    // never coexist (two bodies condense at once; this sets the build's peak memory).
    auto packed_at = [m](int r, int c) {
      return static_cast<std::size_t>(c) * m - static_cast<std::size_t>(c) * (c - 1) / 2 + static_cast<std::size_t>(r - c);
    };
    std::vector<double> packed(static_cast<std::size_t>(m) * (m + 1) / 2, 0.0);
    const int* sup = static_cast<const int*>(L->super);
    const int* spi = static_cast<const int*>(L->pi);
    const int* spx = static_cast<const int*>(L->px);
    const int* srow = static_cast<const int*>(L->s);
    const double* Lx = static_cast<const double*>(L->x);
    for (std::size_t sn = 0; sn < L->nsuper; ++sn) {
      if (sup[sn + 1] <= n - m) continue;
      const int rows = spi[sn + 1] - spi[sn];
      for (int j = std::max(sup[sn], n - m); j < sup[sn + 1]; ++j)
        for (int q = 0; q < rows; ++q)
          if (const int r = srow[spi[sn] + q]; r >= j)
            packed[packed_at(r - (n - m), j - (n - m))] = Lx[spx[sn] + static_cast<std::ptrdiff_t>(j - sup[sn]) * rows + q];
    }
    cholmod_free_factor(&L, &cm);
    cholmod_finish(&cm);
    Lkk = Eigen::MatrixXd::Zero(m, m);
    for (int c = 0; c < m; ++c)
      for (int r = c; r < m; ++r) Lkk(r, c) = packed[packed_at(r, c)];
  }
  Kff = Eigen::SparseMatrix<double>();
  for (int r = 0; r < m; ++r) kept_of[kept_at[r]] = r;
  out.factor_s = since(t_factor);

  // 4. (K^-1)_k,load = S^-1 E, E the unit columns of the load dofs, which come last: with
  //    L_kk = [L11 0; L21 L22], X2 = (L22 L22')^-1 (LAPACK dpotri) and X1 = -L11'^-1 L21' X2.
  //    The compliance keeps the interest rows, the support forces are K_cf over the kept columns.
  const auto t_condense = Clock::now();
  // X2 in place over L22, X1 apart; then X2 alone is kept (below).
  Eigen::MatrixXd X1(n1, nl);
  if (nl > 0) {
    int info = 0;
    const int nl_ = nl, m_ = m;
    double* L22 = Lkk.data() + static_cast<std::ptrdiff_t>(n1) * m + n1;
    dpotri_("L", &nl_, L22, &m_, &info);
    if (info != 0) throw ToolError(fmt::format("{}: LAPACK dpotri failed ({})", rq.name, info));
    auto X2 = Lkk.bottomRightCorner(nl, nl);
    X2.triangularView<Eigen::StrictlyUpper>() = X2.transpose();
    if (n1 > 0) {
      const char tr = 'T', no = 'N', left = 'L', lower = 'L', nonunit = 'N';
      const double one = 1, zero = 0, minus_one = -1;
      const int n1_ = n1;
      const double* L21 = Lkk.data() + n1;  // rows n1.., columns 0..n1-1
      dgemm_(&tr, &no, &n1_, &nl_, &nl_, &one, L21, &m_, L22, &m_, &zero, X1.data(), &n1_);
      dtrsm_(&left, &lower, &tr, &nonunit, &n1_, &nl_, &minus_one, Lkk.data(), &m_, X1.data(), &n1_);
    }
  }
  // L_kk is done with: keep X2 alone before the compliance block is allocated (two bodies condense
  // at once, so their dense blocks set the build's peak memory).
  const Eigen::MatrixXd X2 = Lkk.bottomRightCorner(nl, nl);
  Lkk = Eigen::MatrixXd();
  auto X = [&](int r, Eigen::Index c) { return r < n1 ? X1(r, c) : X2(r - n1, c); };  // (K^-1)_k,load
  const Eigen::Index nld = 2 * static_cast<Eigen::Index>(out.load_nodes.size());
  const Eigen::Index ni = 2 * static_cast<Eigen::Index>(out.interest_nodes.size());
  std::vector<Eigen::Index> column(static_cast<std::size_t>(nld), -1);  // load dof -> column of X
  for (std::size_t j = 0; j < out.load_nodes.size(); ++j)
    for (int d = 0; d < 2; ++d)
      if (const int row = row_of(out.load_nodes[j], d + 1); row >= 0) column[2 * j + d] = kept_of[row] - n1;
  out.compliance = Eigen::MatrixXd::Zero(ni, nld);
  for (std::size_t i = 0; i < out.interest_nodes.size(); ++i)
    for (int d = 0; d < 2; ++d)
      if (const int row = row_of(out.interest_nodes[i], d + 1); row >= 0)
        for (Eigen::Index c = 0; c < nld; ++c)
          if (column[c] >= 0) out.compliance(2 * i + d, c) = X(kept_of[row], column[c]);
  out.support = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(out.support_dofs.size()), nld);
  for (int k = 0; k < Kcf.outerSize(); ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(Kcf, k); it; ++it)
      for (Eigen::Index c = 0; c < nld; ++c)
        if (column[c] >= 0) out.support(it.row(), c) += it.value() * X(kept_of[k], column[c]);
  out.condense_s = since(t_condense);

  // 5. The check: ccx's static solve against the block.
  if (rq.check) {
    const auto t_check = Clock::now();
    const CcxAgreement a = agreement(run.dat, out, loads, job, layer);
    out.check_displacement = a.displacement_max > 0 ? a.displacement_diff / a.displacement_max : 1.0;
    out.check_reaction = a.support_max > 0 ? a.support_diff / a.support_max : 1.0;
    out.check_s = since(t_check);
    // ccx prints 7 significant digits; a broken dof map or clamp is off by O(1).
    if (!(out.check_displacement < 1e-5 && out.check_reaction < 1e-4))
      throw ToolError(fmt::format("{}: ccx's static solve differs from the condensed block by {:.2e} of the largest "
                                  "displacement and {:.2e} of the largest support force (matrix path broken; log: {})",
                                  rq.name, out.check_displacement, out.check_reaction, (job.dir / "stdout.txt").string()));
  }
  return out;
}

CcxAgreement ccx_agreement(const meshing::Mesh& mesh, const BodyCondensation& rq, const CondensedBody& b,
                           const std::map<int, std::array<double, 2>>& loads, const std::string& name,
                           const std::filesystem::path& dir) {
  BodyDeckSpec spec = body_deck(rq, name + ": static solve against the condensed block", false);
  const int layer = layer_offset(mesh, rq, spec);
  CcxJob job = body_job(rq, name, dir, "");
  add_static_step(mesh, loads, spec, job);
  const CcxRun run = run_ccx(job);
  CcxAgreement a = agreement(run.dat, b, loads, job, layer);
  a.wall_s = run.wall_s;
  a.max_rss_kb = run.max_rss_kb;
  return a;
}

void append_condensed_body(std::string& out, const CondensedBody& b) {
  binary::put(out, static_cast<std::int32_t>(b.body));
  binary::put(out, static_cast<std::int32_t>(b.free_dofs));
  binary::put_array(out, b.load_nodes.data(), b.load_nodes.size());
  binary::put_array(out, b.interest_nodes.data(), b.interest_nodes.size());
  binary::put_array(out, b.support_dofs.data(), b.support_dofs.size());
  binary::put_array(out, b.compliance.data(), static_cast<std::size_t>(b.compliance.size()));
  binary::put_array(out, b.support.data(), static_cast<std::size_t>(b.support.size()));
  for (double t : {b.ccx_s, b.read_s, b.factor_s, b.condense_s, b.check_displacement, b.check_reaction, b.check_s})
    binary::put(out, t);
  binary::put(out, static_cast<std::int64_t>(b.max_rss_kb));
}

CondensedBody read_condensed_body(const std::string& in, std::size_t& pos, const std::string& where) {
  binary::Reader r(in, pos, where);
  CondensedBody b;
  b.body = r.get<std::int32_t>();
  b.free_dofs = r.get<std::int32_t>();
  b.load_nodes = r.get_array<int>();
  b.interest_nodes = r.get_array<int>();
  b.support_dofs = r.get_array<std::array<int, 2>>();
  const auto nl = static_cast<Eigen::Index>(2 * b.load_nodes.size());
  const auto ni = static_cast<Eigen::Index>(2 * b.interest_nodes.size());
  b.compliance.resize(ni, nl);
  r.get_into(b.compliance.data(), static_cast<std::size_t>(b.compliance.size()));
  b.support.resize(static_cast<Eigen::Index>(b.support_dofs.size()), nl);
  r.get_into(b.support.data(), static_cast<std::size_t>(b.support.size()));
  for (double* t : {&b.ccx_s, &b.read_s, &b.factor_s, &b.condense_s, &b.check_displacement, &b.check_reaction,
                    &b.check_s})
    *t = r.get<double>();
  b.max_rss_kb = r.get<std::int64_t>();
  if (!std::is_sorted(b.load_nodes.begin(), b.load_nodes.end()) ||
      !std::is_sorted(b.interest_nodes.begin(), b.interest_nodes.end()))
    throw InputError(where + ": corrupt (node lists not sorted)");
  return b;
}

}  // namespace gearval::fem
