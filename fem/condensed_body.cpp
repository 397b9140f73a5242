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

  // 1. ccx stores the stiffness (bore clamped in gearval, not in ccx).
  const CcxJob job = body_job(rq, rq.name, rq.dir,
                              write_body_deck(mesh, body_deck(rq, rq.name + ": stiffness, unconstrained", true)));
  const CcxRun run = run_ccx(job);
  out.ccx_s = run.wall_s;
  out.max_rss_kb = run.max_rss_kb;
  const auto sti = job.dir / "job.sti", dof = job.dir / "job.dof";
  std::error_code ec;
  if (!std::filesystem::exists(sti, ec) || !std::filesystem::exists(dof, ec))
    throw ToolError(fmt::format("ccx job '{}' wrote no stiffness matrix (job.sti / job.dof) (log: {})", job.name,
                                (job.dir / "stdout.txt").string()));
  const auto t_read = Clock::now();
  const StoredStiffness K = parse_stored_stiffness(read_file(sti), read_file(dof), (job.dir / "job").string());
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
  out.read_s = since(t_read);

  // 3. Factorise once, with the kept dofs (every x, y dof of the nodes of interest, and every free
  //    dof coupled to a clamped one) eliminated last (CHOLMOD's constrained AMD, supernodal
  //    Cholesky): the trailing block L_kk of P K P' = L L' is the Cholesky factor of the Schur
  //    complement on the kept dofs, S = L_kk L_kk', and (K^-1)_kk = S^-1. The condensation is
  //    then dense work on S alone; no solve ever runs over the whole body.
  const auto t_factor = Clock::now();
  single_threaded_blas();
  std::vector<int> kept_of(static_cast<std::size_t>(n), -1);
  std::vector<int> kept;
  auto keep = [&](int row) {
    if (row >= 0 && kept_of[row] < 0) kept_of[row] = 0, kept.push_back(row);
  };
  auto row_of = [&](int node, int d) {
    auto it = free_row.find({node, d});
    return it == free_row.end() ? -1 : it->second;
  };
  for (int v : out.interest_nodes) keep(row_of(v, 1)), keep(row_of(v, 2));
  for (int k = 0; k < Kcf.outerSize(); ++k)
    if (Kcf.col(k).nonZeros() > 0) keep(k);
  const int m = static_cast<int>(kept.size());
  Eigen::MatrixXd Lkk = Eigen::MatrixXd::Zero(m, m);
  std::vector<int> kept_at(static_cast<std::size_t>(m));  // trailing position -> free row
  {
    cholmod_common cm;
    cholmod_start(&cm);
    cm.supernodal = CHOLMOD_SUPERNODAL;
    cm.nmethods = 1;
    cm.method[0].ordering = CHOLMOD_GIVEN;
    cm.postorder = 0;  // a postorder could move kept dofs off the end
    Kff.makeCompressed();
    const Eigen::SparseMatrix<double>& Kc = Kff;
    cholmod_sparse A = Eigen::viewAsCholmod(Kc.selfadjointView<Eigen::Upper>());
    std::vector<int> member(static_cast<std::size_t>(n)), perm(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) member[i] = kept_of[i] < 0 ? 0 : 1;
    cholmod_factor* L = nullptr;
    cholmod_sparse* Ls = nullptr;
    auto fail = [&](const std::string& what) {
      if (Ls) cholmod_free_sparse(&Ls, &cm);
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
    const int* P = static_cast<const int*>(L->Perm);
    for (int r = 0; r < m; ++r) {
      kept_at[r] = P[n - m + r];
      if (kept_of[kept_at[r]] < 0) throw fail("the ordering did not put the kept dofs last");
    }
    Ls = cholmod_factor_to_sparse(L, &cm);
    if (!Ls) throw fail("could not read the factor");
    const int* Lp = static_cast<const int*>(Ls->p);
    const int* Li = static_cast<const int*>(Ls->i);
    const double* Lx = static_cast<const double*>(Ls->x);
    for (int j = n - m; j < n; ++j)
      for (int q = Lp[j]; q < Lp[j + 1]; ++q)
        if (Li[q] >= n - m) Lkk(Li[q] - (n - m), j - (n - m)) = Lx[q];
    cholmod_free_sparse(&Ls, &cm);
    cholmod_free_factor(&L, &cm);
    cholmod_finish(&cm);
  }
  for (int r = 0; r < m; ++r) kept_of[kept_at[r]] = r;
  out.factor_s = since(t_factor);

  // 4. (K^-1)_k,load = L_kk^-T L_kk^-1 E, E the unit columns of the free load dofs; the
  //    compliance keeps the interest rows, the support forces are K_cf over the kept columns.
  const auto t_condense = Clock::now();
  const Eigen::Index nl = 2 * static_cast<Eigen::Index>(out.load_nodes.size());
  const Eigen::Index ni = 2 * static_cast<Eigen::Index>(out.interest_nodes.size());
  Eigen::MatrixXd E = Eigen::MatrixXd::Zero(m, nl);
  for (std::size_t j = 0; j < out.load_nodes.size(); ++j)
    for (int d = 0; d < 2; ++d)
      if (const int row = row_of(out.load_nodes[j], d + 1); row >= 0) E(kept_of[row], 2 * j + d) = 1;
  Lkk.triangularView<Eigen::Lower>().solveInPlace(E);
  Lkk.transpose().triangularView<Eigen::Upper>().solveInPlace(E);  // E = (K^-1)_k,load
  out.compliance = Eigen::MatrixXd::Zero(ni, nl);
  for (std::size_t i = 0; i < out.interest_nodes.size(); ++i)
    for (int d = 0; d < 2; ++d)
      if (const int row = row_of(out.interest_nodes[i], d + 1); row >= 0)
        out.compliance.row(2 * i + d) = E.row(kept_of[row]);
  out.support = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(out.support_dofs.size()), nl);
  for (int k = 0; k < Kcf.outerSize(); ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(Kcf, k); it; ++it)
      out.support.row(it.row()) += it.value() * E.row(kept_of[k]);
  out.condense_s = since(t_condense);
  return out;
}

CcxAgreement ccx_agreement(const meshing::Mesh& mesh, const BodyCondensation& rq, const CondensedBody& b,
                           const std::map<int, std::array<double, 2>>& loads, const std::string& name,
                           const std::filesystem::path& dir) {
  BodyDeckSpec spec = body_deck(rq, name + ": static solve against the condensed block", false);
  Eigen::VectorXd load = Eigen::VectorXd::Zero(b.compliance.cols());
  for (const auto& [node, f] : loads) {
    if (f[0] == 0 && f[1] == 0) continue;
    const int l = b.load_index(node);
    if (l < 0) throw InputError(fmt::format("{}: node {} carries no condensed load", name, node));
    spec.loads.push_back({node, f[0], f[1]});
    spec.displacement_nodes.push_back(node);
    load[2 * l] += f[0], load[2 * l + 1] += f[1];
  }
  CcxJob job = body_job(rq, name, dir, write_body_deck(mesh, spec));
  std::set<int> clamped;
  for (const auto& d : b.support_dofs) clamped.insert(d[0]);
  job.expected = {{"displacements", "WATCH", 1.0, static_cast<int>(spec.displacement_nodes.size()), 3, true},
                  {"forces", "FIXED", 1.0, static_cast<int>(clamped.size()), 3, true}};
  const CcxRun run = run_ccx(job);
  CcxAgreement a;
  a.wall_s = run.wall_s;
  a.max_rss_kb = run.max_rss_kb;
  const Eigen::VectorXd u = b.compliance * load, internal = b.support * load;
  const DatBlock& U = *run.dat.find("displacements", "WATCH", 1.0);
  for (std::size_t i = 0; i < U.ids.size(); ++i) {
    const int k = b.interest_index(U.ids[i]);
    if (k < 0) continue;
    a.displacement_diff = std::max(a.displacement_diff, std::hypot(U.values[i][0] - u[2 * k], U.values[i][1] - u[2 * k + 1]));
    a.displacement_max = std::max(a.displacement_max, std::hypot(u[2 * k], u[2 * k + 1]));
  }
  // ccx's RF is the internal force K u, also at a clamped dof that carries a load (a mortar row's
  // slave node on the Hertz model's symmetry line): compared with K_cf u, clamped dofs only.
  std::map<std::array<int, 2>, double> rf;
  const DatBlock& RF = *run.dat.find("forces", "FIXED", 1.0);
  for (std::size_t i = 0; i < RF.ids.size(); ++i)
    for (int d = 0; d < 2; ++d) rf[{RF.ids[i], d + 1}] = RF.values[i][d];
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

void check_condensed_body(const meshing::Mesh& mesh, const BodyCondensation& rq, CondensedBody& b,
                          const std::filesystem::path& dir) {
  std::map<int, std::array<double, 2>> loads;
  for (std::size_t j = 0; j < b.load_nodes.size(); j += 16)
    loads[b.load_nodes[j]] = {100 * std::cos(0.7 * static_cast<double>(j)), 100 * std::sin(0.7 * static_cast<double>(j))};
  const CcxAgreement a = ccx_agreement(mesh, rq, b, loads, rq.name + " (check)", dir);
  b.max_rss_kb = std::max(b.max_rss_kb, a.max_rss_kb);
  b.check_displacement = a.displacement_max > 0 ? a.displacement_diff / a.displacement_max : 1.0;
  b.check_reaction = a.support_max > 0 ? a.support_diff / a.support_max : 1.0;
  b.check_s = a.wall_s;
  // ccx prints 7 significant digits; a broken dof map or clamp is off by O(1).
  if (!(b.check_displacement < 1e-5 && b.check_reaction < 1e-4))
    throw ToolError(fmt::format("{}: ccx's static solve differs from the condensed block by {:.2e} of the largest "
                                "displacement and {:.2e} of the largest support force (matrix path broken; log: {})",
                                rq.name, b.check_displacement, b.check_reaction, (dir / "stdout.txt").string()));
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
