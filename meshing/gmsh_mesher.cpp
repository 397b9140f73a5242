#include "meshing/gmsh_mesher.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <gmsh.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <sstream>

#include "util/error.h"

namespace gearval::meshing {

namespace {

// ---- child side -------------------------------------------------------------------------

void set(const char* name, double v) { gmsh::option::setNumber(name, v); }

int add_point(const Point2& p) { return gmsh::model::geo::addPoint(p[0], p[1], 0.0); }

// Builds one gear as a plane surface with a hole, or as sectors between its cut lines; returns
// the curve tags (outline, then bore).
std::vector<int> build_geometry(const GearOutline& o, std::vector<int>& refine_point_tags) {
  const int centre = add_point(o.centre);
  std::vector<int> tags;
  // Curve tags of a closed chain, and the tag of each curve's start point.
  auto build_chain = [&](const std::vector<OutlineCurve>& curves, std::vector<int>& starts) {
    std::vector<int> chain;
    const int first = add_point(curves.front().points.front());
    int start = first;
    for (std::size_t i = 0; i < curves.size(); ++i) {
      const auto& c = curves[i];
      const int end = i + 1 == curves.size() ? first : add_point(c.points.back());
      for (const auto& rp : o.refine_points)
        if (std::hypot(c.points.back()[0] - rp[0], c.points.back()[1] - rp[1]) < 1e-9)
          refine_point_tags.push_back(end);
      int tag;
      if (c.circle) {
        tag = gmsh::model::geo::addCircleArc(start, centre, end);
      } else {
        std::vector<int> pts = {start};
        for (std::size_t k = 1; k + 1 < c.points.size(); ++k) pts.push_back(add_point(c.points[k]));
        pts.push_back(end);
        tag = gmsh::model::geo::addSpline(pts);
      }
      chain.push_back(tag);
      starts.push_back(start);
      start = end;
    }
    return chain;
  };
  std::vector<int> outer_start, bore_start;
  const std::vector<int> outer = build_chain(o.curves, outer_start);
  const std::vector<int> bore = build_chain(o.bore, bore_start);
  if (o.sector_cuts.empty()) {
    const int outer_loop = gmsh::model::geo::addCurveLoop(outer);
    const int bore_loop = gmsh::model::geo::addCurveLoop(bore);
    gmsh::model::geo::addPlaneSurface({outer_loop, bore_loop});
  } else {
    // Sector i: the outline from cut i to cut i + 1, in along cut i + 1, the bore back to cut i
    // (reversed), out along cut i.
    const std::size_t n = o.sector_cuts.size();
    std::vector<int> cut(n);
    for (std::size_t i = 0; i < n; ++i)
      cut[i] = gmsh::model::geo::addLine(outer_start.at(o.sector_cuts[i].outline), bore_start.at(o.sector_cuts[i].bore));
    for (std::size_t i = 0; i < n; ++i) {
      const auto& a = o.sector_cuts[i];
      const auto& b = o.sector_cuts[(i + 1) % n];
      std::vector<int> loop;
      for (std::size_t k = a.outline; k != b.outline; k = (k + 1) % outer.size()) loop.push_back(outer[k]);
      loop.push_back(cut[(i + 1) % n]);
      for (std::size_t k = b.bore; k != a.bore;) {
        k = (k + bore.size() - 1) % bore.size();
        loop.push_back(-bore[k]);
      }
      loop.push_back(-cut[i]);
      gmsh::model::geo::addPlaneSurface({gmsh::model::geo::addCurveLoop(loop)});
    }
  }
  tags = outer;
  tags.insert(tags.end(), bore.begin(), bore.end());
  return tags;
}

// h_corner + (h_fine - h_corner) r / corner_dist, r the distance to the nearest corner. A
// formula, not a Distance field: the other gear's corners are not vertices of this model.
std::string corner_size_formula(const std::vector<Point2>& corners, const SizeField& s) {
  const double growth = (s.h_fine - s.h_corner) / s.corner_dist;
  std::string f;
  for (std::size_t i = 0; i < corners.size(); ++i) {
    // Parenthesised coordinates: mathex rejects "x - -0.01".
    const std::string term = fmt::format("{:.17g} + {:.17g} * Sqrt((x - ({:.17g}))^2 + (y - ({:.17g}))^2)",
                                         s.h_corner, growth, corners[i][0], corners[i][1]);
    f = i == 0 ? term : fmt::format("Min({}, {})", f, term);
  }
  return f;
}

void write_gear(FILE* out, const GearOutline& o, const SizeField& s, const std::vector<Point2>& corners) {
  std::vector<int> refine_tags;
  const std::vector<int> curve_tags = build_geometry(o, refine_tags);
  gmsh::model::geo::synchronize();

  std::vector<double> fine_curves, round_curves, contact_curves, corner_curves;
  for (std::size_t i = 0; i < o.curves.size(); ++i) {
    if (o.curves[i].fine) fine_curves.push_back(curve_tags[i]);
    if (o.curves[i].contact_refine) contact_curves.push_back(curve_tags[i]);
    if (o.curves[i].corner_refine) corner_curves.push_back(curve_tags[i]);
    if (o.curves[i].edge_round) round_curves.push_back(curve_tags[i]);
  }
  namespace field = gmsh::model::mesh::field;
  // Size min_size up to dist_min from the Distance field d, growing linearly to max_size at
  // dist_max; beyond, max_size, or nothing with stop_at_max (the other fields decide there).
  auto threshold = [](int d, double min_size, double max_size, double dist_min, double dist_max,
                      bool stop_at_max) {
    const int t = field::add("Threshold");
    field::setNumber(t, "InField", d);
    field::setNumber(t, "SizeMin", min_size);
    field::setNumber(t, "SizeMax", max_size);
    field::setNumber(t, "DistMin", dist_min);
    field::setNumber(t, "DistMax", dist_max);
    if (stop_at_max) field::setNumber(t, "StopAtDistMax", 1);
    return t;
  };
  auto curve_distance = [](const std::vector<double>& curves, int points_per_curve) {
    const int d = field::add("Distance");
    field::setNumbers(d, "CurvesList", curves);
    field::setNumber(d, "NumPointsPerCurve", points_per_curve);
    return d;
  };
  std::vector<double> fields;
  if (!fine_curves.empty())
    fields.push_back(threshold(curve_distance(fine_curves, 200), s.h_fine, s.h_far, 0.0, s.fine_dist_max, false));
  if (!refine_tags.empty()) {
    const int d = field::add("Distance");
    field::setNumbers(d, "PointsList", std::vector<double>(refine_tags.begin(), refine_tags.end()));
    fields.push_back(threshold(d, s.h_contact, s.h_far, s.contact_dist_min, s.contact_dist_max, false));
  }
  if (!contact_curves.empty())  // the same grading about a whole flank as about a contact point
    fields.push_back(threshold(curve_distance(contact_curves, 400), s.h_contact, s.h_far, s.contact_dist_min,
                               s.contact_dist_max, false));
  if (s.h_corner > 0 && !corner_curves.empty())  // as about a corner point, along a flank segment
    fields.push_back(threshold(curve_distance(corner_curves, 200), s.h_corner, s.h_fine, 0.0, s.corner_dist, true));
  if (s.h_round > 0 && !round_curves.empty())  // h_fine beyond corner_dist: only near the rounds
    fields.push_back(threshold(curve_distance(round_curves, 20), s.h_round, s.h_fine, 0.0, s.corner_dist, true));
  if (s.h_corner > 0 && !corners.empty()) {
    const int c = gmsh::model::mesh::field::add("MathEval");
    gmsh::model::mesh::field::setString(c, "F", corner_size_formula(corners, s));
    fields.push_back(c);
  }
  if (fields.empty()) {
    const int c = gmsh::model::mesh::field::add("MathEval");
    gmsh::model::mesh::field::setString(c, "F", fmt::format("{:.17g}", s.h_far));
    fields.push_back(c);
  }
  const int mn = gmsh::model::mesh::field::add("Min");
  gmsh::model::mesh::field::setNumbers(mn, "FieldsList", fields);
  gmsh::model::mesh::field::setAsBackgroundMesh(mn);

  gmsh::model::mesh::generate(2);

  std::vector<std::size_t> node_tags;
  std::vector<double> coord, param;
  gmsh::model::mesh::getNodes(node_tags, coord, param, -1, -1, false, false);
  std::fprintf(out, "N %zu\n", node_tags.size());
  for (std::size_t i = 0; i < node_tags.size(); ++i)
    std::fprintf(out, "%zu %.17g %.17g\n", node_tags[i], coord[3 * i], coord[3 * i + 1]);

  std::vector<int> types;
  std::vector<std::vector<std::size_t>> etags, enodes;
  gmsh::model::mesh::getElements(types, etags, enodes, 2, -1);
  std::size_t total = 0;
  for (const auto& t : etags) total += t.size();
  std::fprintf(out, "E %zu\n", total);
  for (std::size_t k = 0; k < types.size(); ++k) {
    const std::size_t nn = enodes[k].size() / etags[k].size();
    for (std::size_t e = 0; e < etags[k].size(); ++e) {
      std::fprintf(out, "%d", types[k]);
      for (std::size_t j = 0; j < nn; ++j) std::fprintf(out, " %zu", enodes[k][e * nn + j]);
      std::fprintf(out, "\n");
    }
  }
  for (std::size_t i = 0; i < curve_tags.size(); ++i) {
    std::vector<int> lt;
    std::vector<std::vector<std::size_t>> ltags, lnodes;
    gmsh::model::mesh::getElements(lt, ltags, lnodes, 1, curve_tags[i]);
    std::size_t nl = 0;
    for (const auto& t : ltags) nl += t.size();
    std::vector<std::size_t> cn;
    std::vector<double> cc, cp;
    gmsh::model::mesh::getNodes(cn, cc, cp, 1, curve_tags[i], false, false);
    std::fprintf(out, "C %zu %zu %zu\n", i, nl, cn.size());
    for (std::size_t k = 0; k < lt.size(); ++k) {
      const std::size_t nn = lnodes[k].size() / ltags[k].size();
      for (std::size_t e = 0; e < ltags[k].size(); ++e) {
        std::fprintf(out, "%zu", nn);
        for (std::size_t j = 0; j < nn; ++j) std::fprintf(out, " %zu", lnodes[k][e * nn + j]);
        std::fprintf(out, "\n");
      }
    }
    for (std::size_t n : cn) std::fprintf(out, "%zu\n", n);
  }
}

[[noreturn]] void child_main(int data_fd, const std::vector<const GearOutline*>& outlines,
                             const SizeField& sizes, ElementType type, int algorithm, bool shared_corners) {
  FILE* out = fdopen(data_fd, "w");
  if (!out) _exit(5);
  auto fail = [out](const std::string& msg) {
    std::string last;
    try {
      gmsh::logger::getLastError(last);
    } catch (...) {
    }
    std::fprintf(out, "ERROR %s%s%s\n", msg.c_str(), last.empty() ? "" : ": ", last.c_str());
    std::fflush(out);
    _exit(2);
  };
  try {
    gmsh::initialize(0, nullptr, false);
    set("General.Terminal", 1);
    set("General.Verbosity", 4);  // errors, warnings, info: the last lines name what crashed
    set("General.NumThreads", 1);  // determinism
    set("Mesh.MaxNumThreads2D", 1);
    set("Geometry.AutoCoherence", 0);
    set("Mesh.MeshSizeExtendFromBoundary", 0);
    set("Mesh.MeshSizeFromPoints", 0);
    set("Mesh.MeshSizeFromCurvature", 0);
    set("Mesh.MeshSizeMax", sizes.h_far);
    set("Mesh.LcIntegrationPrecision", sizes.integration_precision);
    const bool quads = type == ElementType::quad4 || type == ElementType::quad8;
    const bool quadratic = type == ElementType::tri6 || type == ElementType::quad8;
    // Algorithm 8 (Frontal-Delaunay for quads) segfaults in Gmsh 4.8.4. For quads, Delaunay (5)
    // + Blossom: on the coarse far teeth Frontal-Delaunay (6) + Blossom left near-degenerate
    // quads (min scaled Jacobian 0.18, inverted quad8 at level 0) where 5 gives 0.53 and
    // det J ratio > 0.2 at levels 0-4. Triangles: Frontal-Delaunay (6), the better triangles.
    set("Mesh.Algorithm", algorithm > 0 ? algorithm : quads ? 5 : 6);
    set("Mesh.RecombineAll", quads ? 1 : 0);
    set("Mesh.RecombinationAlgorithm", 1);
    set("Mesh.ElementOrder", quadratic ? 2 : 1);
    set("Mesh.SecondOrderIncomplete", 1);  // 8-node quads (CPS8), not 9-node
    std::vector<Point2> corners;
    for (const GearOutline* o : outlines) corners.insert(corners.end(), o->corner_points.begin(), o->corner_points.end());
    for (std::size_t g = 0; g < outlines.size(); ++g) {
      gmsh::model::add(outlines[g]->name);
      std::fprintf(out, "GEAR %zu\n", g);
      write_gear(out, *outlines[g], sizes, shared_corners ? corners : outlines[g]->corner_points);
      gmsh::model::remove();
    }
    gmsh::finalize();
  } catch (const std::exception& e) {
    fail(e.what());
  } catch (const std::string& e) {
    fail(e);
  } catch (const char* e) {
    fail(e);
  } catch (...) {
    fail("Gmsh raised an error");
  }
  std::fprintf(out, "END\n");
  std::fflush(out);
  _exit(0);
}

// ---- parent side ------------------------------------------------------------------------

std::string tail_lines(const std::string& log, int n) {
  std::vector<std::string> lines;
  std::istringstream in(log);
  std::string l;
  while (std::getline(in, l))
    if (!l.empty()) lines.push_back(l);
  std::string out;
  for (std::size_t i = lines.size() > static_cast<std::size_t>(n) ? lines.size() - n : 0;
       i < lines.size(); ++i)
    out += (out.empty() ? "" : " | ") + lines[i];
  return out;
}

MesherResult parse(const std::string& data, std::size_t gears, const std::string& context) {
  MesherResult r;
  std::istringstream in(data);
  std::string word;
  auto bad = [&](const std::string& what) {
    return ToolError(fmt::format("{}: garbled mesh data from the Gmsh child ({})", context, what));
  };
  if (!(in >> word)) throw bad("empty");
  while (word != "END") {
    if (word != "GEAR") throw bad("expected GEAR, got '" + word.substr(0, 40) + "'");
    std::size_t g;
    in >> g;
    if (g != r.gears.size()) throw bad("gear index");
    RawMesh m;
    std::size_t n;
    in >> word >> n;
    if (word != "N") throw bad("expected N");
    m.node_tags.resize(n);
    m.xy.resize(2 * n);
    for (std::size_t i = 0; i < n; ++i) in >> m.node_tags[i] >> m.xy[2 * i] >> m.xy[2 * i + 1];
    in >> word >> n;
    if (word != "E") throw bad("expected E");
    m.elements.resize(n);
    for (auto& e : m.elements) {
      in >> e.gmsh_type;
      const int nn = e.gmsh_type == 2 ? 3 : e.gmsh_type == 3 ? 4 : e.gmsh_type == 9 ? 6
                   : e.gmsh_type == 16 ? 8 : -1;
      if (nn < 0) throw bad(fmt::format("unexpected element type {}", e.gmsh_type));
      e.nodes.resize(nn);
      for (auto& t : e.nodes) in >> t;
    }
    while (in >> word && word == "C") {
      std::size_t idx, nl, nc;
      in >> idx >> nl >> nc;
      if (idx != m.curve_lines.size()) throw bad("curve index");
      std::vector<std::vector<std::size_t>> lines(nl);
      for (auto& l : lines) {
        std::size_t nn;
        in >> nn;
        l.resize(nn);
        for (auto& t : l) in >> t;
      }
      std::vector<std::size_t> cn(nc);
      for (auto& t : cn) in >> t;
      m.curve_lines.push_back(std::move(lines));
      m.curve_nodes.push_back(std::move(cn));
    }
    if (!in) throw bad("truncated");
    r.gears.push_back(std::move(m));
  }
  if (r.gears.size() != gears) throw bad("missing gears or END");
  return r;
}

}  // namespace

MesherResult mesh_outlines(const std::vector<const GearOutline*>& outlines, const SizeField& sizes,
                           ElementType type, const std::string& context, double timeout_seconds,
                           int algorithm, bool shared_corners) {
  int data[2], log[2];
  if (pipe(data) != 0 || pipe(log) != 0)
    throw ToolError(fmt::format("{}: cannot create pipes for the Gmsh child: {}", context,
                                std::strerror(errno)));
  std::fflush(stdout);
  std::fflush(stderr);
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid < 0)
    throw ToolError(fmt::format("{}: cannot fork the Gmsh child: {}", context, std::strerror(errno)));
  if (pid == 0) {
    close(data[0]);
    close(log[0]);
    dup2(log[1], STDOUT_FILENO);
    dup2(log[1], STDERR_FILENO);
    close(log[1]);
    child_main(data[1], outlines, sizes, type, algorithm, shared_corners);
  }
  close(data[1]);
  close(log[1]);
  std::string out, errlog;
  bool open_data = true, open_log = true, timed_out = false;
  char buf[65536];
  while (open_data || open_log) {
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (elapsed > timeout_seconds) {
      timed_out = true;
      kill(pid, SIGKILL);
      break;
    }
    pollfd fds[2];
    int nf = 0;
    if (open_data) fds[nf++] = {data[0], POLLIN, 0};
    if (open_log) fds[nf++] = {log[0], POLLIN, 0};
    const int rc = poll(fds, nf, 200);
    if (rc < 0 && errno != EINTR) break;
    for (int i = 0; i < nf; ++i) {
      if (!(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      const ssize_t k = read(fds[i].fd, buf, sizeof buf);
      const bool is_data = fds[i].fd == data[0];
      if (k > 0) {
        (is_data ? out : errlog).append(buf, static_cast<std::size_t>(k));
      } else if (k == 0 || (k < 0 && errno != EINTR && errno != EAGAIN)) {
        (is_data ? open_data : open_log) = false;
      }
    }
  }
  close(data[0]);
  close(log[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  MesherResult result;
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::string gmsh_says = tail_lines(errlog, 4);
  if (timed_out)
    throw ToolError(fmt::format("{}: Gmsh did not finish within {:.0f} s and was killed{}{}",
                                context, timeout_seconds, gmsh_says.empty() ? "" : "; Gmsh: ",
                                gmsh_says));
  const auto err = out.find("ERROR ");
  if (err != std::string::npos) {
    const std::string msg = out.substr(err + 6, out.find('\n', err) - err - 6);
    throw ToolError(fmt::format("{}: Gmsh refused the geometry: {}{}{}", context, msg,
                                gmsh_says.empty() ? "" : "; log: ", gmsh_says));
  }
  if (WIFSIGNALED(status))
    throw ToolError(fmt::format("{}: Gmsh crashed (signal {}, {}){}{}", context, WTERMSIG(status),
                                strsignal(WTERMSIG(status)), gmsh_says.empty() ? "" : "; Gmsh: ",
                                gmsh_says));
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw ToolError(fmt::format("{}: Gmsh child exited with status {}{}{}", context,
                                WEXITSTATUS(status), gmsh_says.empty() ? "" : "; Gmsh: ", gmsh_says));
  result = [&] {
    MesherResult r = parse(out, outlines.size(), context);
    r.seconds = result.seconds;
    r.log = errlog;
    return r;
  }();
  std::istringstream in(errlog);
  std::string line;
  while (std::getline(in, line))
    if (line.find("Warning") != std::string::npos) result.warnings.push_back("Gmsh: " + line);
  return result;
}

}  // namespace gearval::meshing
