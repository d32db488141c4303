/* toppra_peer: fsa's half-planes -> controllable sets against TOPP-RA's C++
 * backward pass (Seidel LPs), on the same rows, in one process (issue 13
 * item 3: ">= 2x faster than TOPP-RA's C++ backward pass").
 *
 *   toppra_peer [--reps N] [--json FILE] CASE.csv...
 *
 * Each CASE is a raw half-plane file as fsa-bench --constraints reads it
 * (k,s,a,b,c: a*sdd + b*sd^2 + c <= 0 at grid point k of arc length s;
 * fsa-bench --write-cases DIR writes its six constraints_vs_toppra cases).
 * Both sides solve the same problem: each point's set is the box
 * |sdd| <= 1000, 0 <= sd^2 <= 10000 cut by its rows, x_end = 0, the file's
 * grid.
 *   fsa:     csv_build + csv_pass (tools/csv_clip.h: the very calls
 *            fsa-bench times, each point's polygon from its rows and the
 *            backward pass of the core's public API), timed together; and
 *            csv_pass_rows (fsa_reach_profile_rows: the sets straight from
 *            the rows, no polygon), the route the ratio is taken on;
 *   TOPP-RA: PathParametrizationAlgorithm::computeControllableSets, its
 *            backward pass (two Seidel 2-D LPs per stage), after the setup
 *            (Solver::initialize: the per-stage LP rows), which is timed
 *            apart. The rows reach TOPP-RA as one LinearConstraint with
 *            collocation discretisation (the stage's rows only, as fsa's
 *            Omega_k), F = I, g = 0, and the box as its u and x bounds.
 * The three are timed in turn (which goes first rotates every repetition),
 * so load hits them alike; medians, p99 and max over N repetitions.
 * The sets are checked to agree before anything is timed (exit status 1
 * if not). TOPP-RA's source is not part of this repository: make
 * bench-toppra TOPPRA_SRC=DIR builds its library and this driver. */
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <memory>
#include <string>
#include <vector>

#include <toppra/algorithm/toppra.hpp>
#include <toppra/constraint.hpp>
#include <toppra/geometric_path.hpp>
#include <toppra/solver/seidel.hpp>

extern "C" {
#include "fsa_constraints_csv.h"
}
#include "csv_clip.h"

namespace {

volatile double sink;

double now_ns()
{
    timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e9 + (double)ts.tv_nsec;
}

struct Stats {
    double med = 0, p99 = 0, max = 0;
};

/* Median, p99 (nearest rank, as fsa-bench) and maximum. */
Stats stats_of(std::vector<double> v)
{
    Stats r;
    if (v.empty()) {
        return r;
    }
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    r.med = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
    long k = (long)std::ceil(0.99 * (double)n) - 1;
    r.p99 = v[(size_t)std::max(0L, k)];
    r.max = v[n - 1];
    return r;
}

/* TOPP-RA wants a geometric path only for its interval here: the rows are
 * given, not derived from a path's derivatives. */
class GridPath : public toppra::GeometricPath {
public:
    GridPath(double s0, double s1) : toppra::GeometricPath(1), m_s0(s0), m_s1(s1) {}
    toppra::Vector eval_single(toppra::value_type, int) const override
    {
        return toppra::Vector::Zero(1);
    }
    toppra::Bound pathInterval() const override
    {
        toppra::Bound b;
        b << m_s0, m_s1;
        return b;
    }

private:
    double m_s0, m_s1;
};

/* The file's rows as one TOPP-RA constraint: a_i u + b_i x + c_i in
 * {v : F v <= g} with F = I, g = 0, i.e. a u + b x + c <= 0 row by row;
 * a point with fewer rows than the most is padded with 0 u + 0 x - 1 <= 0
 * (always true). Collocation: stage k sees point k's rows only. The box's
 * x side is the constraint's x bound. Its u side cannot be a u bound:
 * TOPP-RA 0.6.2's LinearConstraint::allocateParams takes the u bounds by
 * value, so they are never sized and computeParams_impl writes past an
 * empty vector; with_u_rows adds |u| <= 1000 as two more rows instead
 * (run_case tries without first: the x_next rows bound u already, and
 * where the sets agree without them the u box does not bind). */
class RawRows : public toppra::LinearConstraint {
public:
    RawRows(const fsa_constraints &c, int rows, bool with_u_rows)
        : toppra::LinearConstraint(rows + (with_u_rows ? 2 : 0), rows + (with_u_rows ? 2 : 0),
                                   true, false, true),
          m_c(c), m_rows(rows), m_u_rows(with_u_rows)
    {
        discretizationType(toppra::Collocation);
    }

protected:
    void computeParams_impl(const toppra::GeometricPath &, const toppra::Vector &,
                            toppra::Vectors &a, toppra::Vectors &b, toppra::Vectors &c,
                            toppra::Matrices &F, toppra::Vectors &g, toppra::Bounds &,
                            toppra::Bounds &xbound) override
    {
        F[0].setIdentity();
        g[0].setZero();
        for (int k = 0; k < m_c.n_points; ++k) {
            a[k].setZero();
            b[k].setZero();
            c[k].setConstant(-1.0);
            for (int r = m_c.first[k], i = 0; r < m_c.first[k + 1]; ++r, ++i) {
                a[k][i] = m_c.abc[3 * r];
                b[k][i] = m_c.abc[3 * r + 1];
                c[k][i] = m_c.abc[3 * r + 2];
            }
            if (m_u_rows) {
                a[k][m_rows] = 1.0;
                c[k][m_rows] = -CSV_BOX_U;
                a[k][m_rows + 1] = -1.0;
                c[k][m_rows + 1] = -CSV_BOX_U;
            }
            xbound[k] << 0.0, CSV_BOX_X;
        }
    }

private:
    const fsa_constraints &m_c;
    int m_rows;
    bool m_u_rows;
};

/* TOPP-RA's algorithm with its backward pass callable alone. */
class Peer : public toppra::algorithm::TOPPRA {
public:
    Peer(toppra::LinearConstraintPtrs cs, const toppra::GeometricPathPtr &path,
         const toppra::Vector &grid)
        : toppra::algorithm::TOPPRA(std::move(cs), path)
    {
        toppra::Bound xb;
        xb << 0.0, CSV_BOX_X; /* the box's sd^2 bound (its default is 100) */
        setInitialXBounds(xb);
        setGridpoints(grid);
        solver(std::make_shared<toppra::solver::Seidel>());
    }
    /* Solver::initialize: every stage's LP rows (the setup). */
    void setup()
    {
        initialize();
        m_solver->setupSolver();
    }
    /* The controllable sets, x_end = 0. */
    bool backward()
    {
        toppra::Bound end;
        end << 0.0, 0.0;
        return computeControllableSets(end) == toppra::ReturnCode::OK;
    }
    const toppra::Matrix &sets() const { return m_data.controllable_sets; }
};

struct CaseFig {
    std::string file;
    int points = 0, rows = 0, max_rows = 0;
    Stats fsa, fsa_pass, fsa_rows, toppra, toppra_setup;
    double dev_abs = 0, dev_rel = 0, cap_fsa = 0, cap_toppra = 0;
    int kept = 0;
    bool u_rows = false; /* TOPP-RA needed the u box as rows */
};

/* Sets agree when every bound differs by at most TOL_ABS + TOL_REL |x|
 * (m^2/s^2). Both sides compute the same exact sets; they part by rounding:
 * fsa clips normalised rows at 1e-9 and walks polygon edges, Seidel solves
 * raw rows with its own 1e-10-scale tolerances and a 1e-9 tilt of its
 * objective (g = (+-1e-9, -+1)); over up to 1024 stages an error of a few
 * ulps per stage of x <= 1e4 stays far below 1e-6 relative. */
const double TOL_ABS = 1e-7, TOL_REL = 1e-6;

/* Whether fsa's K and TOPP-RA's sets T agree at every point (both bounds);
 * the largest deviations into out; the first disagreement printed when
 * file is given. */
bool agree(const std::vector<fsa_interval> &K, const toppra::Matrix &T, int n, CaseFig &out,
           const char *file)
{
    out.dev_abs = out.dev_rel = 0.0;
    bool ok = true;
    for (int k = 0; k < n; ++k) {
        const double f[2] = {K[(size_t)k].lo, K[(size_t)k].hi};
        for (int j = 0; j < 2; ++j) {
            const double d = std::fabs(f[j] - T(k, j));
            const double tol = TOL_ABS + TOL_REL * std::fabs(T(k, j));
            out.dev_abs = std::max(out.dev_abs, d);
            out.dev_rel = std::max(out.dev_rel, d / std::max(1.0, std::fabs(T(k, j))));
            if (!(d <= tol)) {
                if (ok && file != nullptr) {
                    std::fprintf(stderr, "toppra_peer: %s: k = %d: fsa K = [%.17g, %.17g], "
                                         "TOPP-RA [%.17g, %.17g]: they differ by more than "
                                         "%g + %g |x|\n",
                                 file, k, f[0], f[1], T(k, 0), T(k, 1), TOL_ABS, TOL_REL);
                }
                ok = false;
            }
        }
    }
    return ok;
}

int run_case(const char *file, int reps, CaseFig &out)
{
    fsa_constraints c;
    fsa_file_error err;
    std::memset(&err, 0, sizeof err);
    if (fsa_read_constraints_csv(file, &c, &err) != FSA_FILE_OK) {
        std::fprintf(stderr, "toppra_peer: %s:%d: %s\n", err.file, err.line, err.msg);
        return 2;
    }
    std::unique_ptr<fsa_constraints, void (*)(fsa_constraints *)> keep(&c, fsa_constraints_free);
    const int n = c.n_points;
    int max_rows = 1;
    for (int k = 0; k < n; ++k) {
        max_rows = std::max(max_rows, c.first[k + 1] - c.first[k]);
    }
    out.file = file;
    out.points = n;
    out.rows = c.n_rows;
    out.max_rows = max_rows;
    if (n < 2) {
        std::fprintf(stderr, "toppra_peer: %s: needs at least 2 points\n", file);
        return 2;
    }

    /* fsa */
    std::vector<fsa_polygon> poly((size_t)n);
    std::vector<fsa_interval> K((size_t)n);
    csv_window w;
    csv_window_init(&w, &c, poly.data());
    std::vector<fsa_interval> KR((size_t)n);
    int kept_rows = -1;
    if (csv_build(&w) != 0 || csv_pass(&w, K.data(), &out.kept) != FSA_OK) {
        std::fprintf(stderr, "toppra_peer: %s: fsa failed (polygon overflow)\n", file);
        return 2;
    }
    if (csv_pass_rows(&c, KR.data(), &kept_rows) != FSA_OK || kept_rows != out.kept) {
        std::fprintf(stderr, "toppra_peer: %s: fsa's rows route failed (more than %d rows a "
                             "point?)\n", file, FSA_POLY_ROWS_MAX - 2);
        return 2;
    }

    /* TOPP-RA: without the u box first, with it as rows if the sets part */
    toppra::Vector grid(n);
    for (int k = 0; k < n; ++k) {
        grid[k] = c.s[k];
    }
    auto path = std::make_shared<GridPath>(c.s[0], c.s[n - 1]);
    if (out.kept < n) {
        std::fprintf(stderr, "toppra_peer: %s: impassable at k = %d: TOPP-RA has no restart, "
                             "the sets are not comparable\n", file, out.kept);
        return 1;
    }
    toppra::LinearConstraintPtrs cs;
    std::unique_ptr<Peer> peer;
    for (int attempt = 0; attempt < 2; ++attempt) {
        out.u_rows = attempt == 1;
        cs = {std::make_shared<RawRows>(c, max_rows, out.u_rows)};
        peer.reset(new Peer(cs, path, grid));
        peer->setup();
        if (!peer->backward()) {
            std::fprintf(stderr, "toppra_peer: %s: TOPP-RA's backward pass failed (%s)\n", file,
                         peer->getErrorMessage().c_str());
            return 1;
        }
        if (agree(K, peer->sets(), n, out, attempt == 1 ? file : nullptr)) {
            CaseFig rows_dev;
            if (!agree(KR, peer->sets(), n, rows_dev, file)) {
                return 1; /* the rows route must give TOPP-RA's sets too */
            }
            out.dev_abs = std::max(out.dev_abs, rows_dev.dev_abs);
            out.dev_rel = std::max(out.dev_rel, rows_dev.dev_rel);
            break;
        }
        if (attempt == 1) {
            return 1;
        }
    }
    out.cap_fsa = std::sqrt(std::max(0.0, K[0].hi));
    out.cap_toppra = std::sqrt(std::max(0.0, peer->sets()(0, 1)));

    /* Timing, alternating */
    std::vector<double> tf, tp, tr, tt, ts;
    for (int r = 0; r < reps; ++r) {
        for (int turn = 0; turn < 3; ++turn) {
            const int side = (turn + r) % 3;
            if (side == 2) {
                double t0 = now_ns();
                (void)csv_pass_rows(&c, KR.data(), &kept_rows);
                double t1 = now_ns();
                tr.push_back(t1 - t0);
                sink = sink + KR[0].hi;
            } else if (side == 0) {
                double t0 = now_ns();
                (void)csv_build(&w);
                (void)csv_pass(&w, K.data(), &out.kept);
                double t1 = now_ns();
                (void)csv_pass(&w, K.data(), &out.kept);
                double t2 = now_ns();
                tf.push_back(t1 - t0);
                tp.push_back(t2 - t1);
                sink = sink + K[0].hi;
            } else {
                double t0 = now_ns();
                (void)peer->backward();
                double t1 = now_ns();
                tt.push_back(t1 - t0);
                sink = sink + peer->sets()(0, 1);
            }
        }
        if (r % 8 == 0) { /* the setup, now and then: a fresh solver each time */
            Peer fresh(cs, path, grid);
            double t0 = now_ns();
            fresh.setup();
            double t1 = now_ns();
            ts.push_back(t1 - t0);
        }
    }
    out.fsa = stats_of(tf);
    out.fsa_pass = stats_of(tp);
    out.fsa_rows = stats_of(tr);
    out.toppra = stats_of(tt);
    out.toppra_setup = stats_of(ts);
    return 0;
}

void cpu_model(char *buf, size_t len)
{
    std::snprintf(buf, len, "unknown");
    FILE *f = std::fopen("/proc/cpuinfo", "r");
    if (f == nullptr) {
        return;
    }
    char line[512];
    while (std::fgets(line, sizeof line, f) != nullptr) {
        const char *colon = std::strchr(line, ':');
        if (std::strncmp(line, "model name", 10) == 0 && colon != nullptr) {
            const char *p = colon + 1;
            while (*p == ' ' || *p == '\t') {
                ++p;
            }
            std::snprintf(buf, len, "%.*s", (int)std::strcspn(p, "\r\n"), p);
            break;
        }
    }
    std::fclose(f);
}

void json_stats(FILE *f, const char *key, const Stats &s)
{
    std::fprintf(f, "\"%s\": {\"median\": %.6g, \"p99\": %.6g, \"max\": %.6g}", key, s.med * 1e-3,
                 s.p99 * 1e-3, s.max * 1e-3);
}

/* The file's base name without .csv. */
std::string case_name(const std::string &file)
{
    std::string b = file.substr(file.find_last_of('/') + 1);
    return b.size() > 4 && b.compare(b.size() - 4, 4, ".csv") == 0 ? b.substr(0, b.size() - 4) : b;
}

void write_json(FILE *f, const std::vector<CaseFig> &figs, int reps, const char *cpu)
{
    double load1 = 0.0; /* the 1-minute load average, 0 if unknown */
    FILE *lf = std::fopen("/proc/loadavg", "r");
    if (lf != nullptr) {
        char line[128];
        if (std::fgets(line, sizeof line, lf) != nullptr) {
            load1 = std::strtod(line, nullptr);
        }
        std::fclose(lf);
    }
    std::fprintf(f, "{\"cpu\": \"%s\", \"loadavg_1min\": %.2f, \"reps\": %d, "
                    "\"toppra_solver\": \"Seidel\", \"tolerance\": {\"abs\": %g, \"rel\": %g}, "
                    "\"cases\": [",
                 cpu, load1, reps, TOL_ABS, TOL_REL);
    for (size_t i = 0; i < figs.size(); ++i) {
        const CaseFig &c = figs[i];
        std::fprintf(f, "%s\n  {\"case\": \"%s\", \"points\": %d, \"halfplanes_per_point\": %d, "
                        "\"halfplanes\": %d, ",
                     i ? "," : "", case_name(c.file).c_str(), c.points, c.max_rows, c.rows);
        json_stats(f, "fsa_clip_pass_us", c.fsa);
        std::fprintf(f, ", ");
        json_stats(f, "fsa_pass_us", c.fsa_pass);
        std::fprintf(f, ", ");
        json_stats(f, "fsa_rows_pass_us", c.fsa_rows);
        std::fprintf(f, ", ");
        json_stats(f, "toppra_pass_us", c.toppra);
        std::fprintf(f, ", ");
        json_stats(f, "toppra_setup_us", c.toppra_setup);
        std::fprintf(f, ", \"toppra_u_box_rows\": %s", c.u_rows ? "true" : "false");
        std::fprintf(f, ", \"ratio\": %.6g, \"ratio_p99\": %.6g, \"ratio_with_setup\": %.6g, "
                        "\"ratio_clip_pass\": %.6g, \"cap_mps\": %.12g, "
                        "\"cap_toppra_mps\": %.12g, \"max_abs_dev\": %.3g, \"max_rel_dev\": %.3g}",
                     c.toppra.med / c.fsa_rows.med, c.toppra.p99 / c.fsa_rows.p99,
                     (c.toppra.med + c.toppra_setup.med) / c.fsa_rows.med, c.toppra.med / c.fsa.med,
                     c.cap_fsa, c.cap_toppra, c.dev_abs, c.dev_rel);
    }
    bool all = !figs.empty();
    for (const CaseFig &c : figs) {
        all = all && c.toppra.med >= 2.0 * c.fsa_rows.med;
    }
    std::fprintf(f, "\n], \"ratio_ge_2x_every_case\": %s}\n", all ? "true" : "false");
}

} // namespace

int main(int argc, char **argv)
{
    int reps = 201;
    const char *json = nullptr;
    std::vector<const char *> files;
    for (int i = 1; i < argc; ++i) {
        if (std::strcmp(argv[i], "--reps") == 0 && i + 1 < argc) {
            char *end = nullptr;
            const long r = std::strtol(argv[++i], &end, 10);
            reps = *end == '\0' && r >= 1 && r <= 100000 ? (int)r : 0;
            if (reps < 1) {
                std::fprintf(stderr, "toppra_peer: --reps wants 1..100000\n");
                return 2;
            }
        } else if (std::strcmp(argv[i], "--json") == 0 && i + 1 < argc) {
            json = argv[++i];
        } else if (argv[i][0] == '-') {
            std::fprintf(stderr, "usage: toppra_peer [--reps N] [--json FILE] CASE.csv...\n");
            return 2;
        } else {
            files.push_back(argv[i]);
        }
    }
    if (files.empty()) {
        std::fprintf(stderr, "usage: toppra_peer [--reps N] [--json FILE] CASE.csv...\n");
        return 2;
    }
    char cpu[256];
    cpu_model(cpu, sizeof cpu);
    std::vector<CaseFig> figs;
    for (const char *file : files) {
        CaseFig f;
        int rc = run_case(file, reps, f);
        if (rc != 0) {
            return rc;
        }
        figs.push_back(f);
    }
    std::printf("half-planes -> controllable sets: fsa (polygons + backward pass, and the sets\n"
                "straight from the rows) against TOPP-RA's C++ backward pass (Seidel), same rows,\n"
                "one process, in turn; %s, %d reps\n",
                cpu, reps);
    std::printf("  %-16s %6s %4s %9s %9s %8s %8s %9s %8s %8s %8s %7s %7s %9s\n", "case", "points",
                "hp", "fsa poly", "fsa rows", "p99", "max", "TOPP-RA", "p99", "max", "setup",
                "ratio", "r.poly", "max_dev");
    for (const CaseFig &c : figs) {
        std::printf("  %-16s %6d %4d %9.2f %9.2f %8.2f %8.2f %9.2f %8.2f %8.2f %8.2f %6.2fx %6.2fx "
                    "%9.2g\n",
                    case_name(c.file).c_str(), c.points, c.max_rows, c.fsa.med * 1e-3,
                    c.fsa_rows.med * 1e-3, c.fsa_rows.p99 * 1e-3, c.fsa_rows.max * 1e-3,
                    c.toppra.med * 1e-3, c.toppra.p99 * 1e-3, c.toppra.max * 1e-3,
                    c.toppra_setup.med * 1e-3, c.toppra.med / c.fsa_rows.med,
                    c.toppra.med / c.fsa.med, c.dev_rel);
    }
    bool all = true;
    for (const CaseFig &c : figs) {
        all = all && c.toppra.med >= 2.0 * c.fsa_rows.med;
    }
    std::printf("  target (issue 13): >= 2x TOPP-RA on every case %s\n", all ? "PASS" : "FAIL");
    std::printf("  (us, medians; p99 and max of the rows route; ratio = TOPP-RA backward pass /\n"
                "   fsa rows route (csv_pass_rows), r.poly = / fsa polygons + pass; setup:\n"
                "   TOPP-RA's per-stage LP rows, not in its figure; max_dev: largest |K\n"
                "   difference| / max(1, |K|), m^2/s^2, every point's lo and hi, both routes)\n");
    if (json != nullptr) {
        FILE *f = std::fopen(json, "w");
        if (f == nullptr) {
            std::fprintf(stderr, "toppra_peer: %s: cannot write\n", json);
            return 1;
        }
        write_json(f, figs, reps, cpu);
        if (std::fclose(f) != 0) {
            std::fprintf(stderr, "toppra_peer: %s: write error\n", json);
            return 1;
        }
        std::printf("  written to %s\n", json);
    }
    return 0;
}
