/*
 * Independent cross-check of the core's planar FSA against a direct
 * force-space feasibility test written with Eigen (docs/model.md §Planes,
 * projections", "From forces to half-planes"; include/fsa/planes.h).
 *
 * The core reduces the contact-force limits of a planar problem to
 * half-planes in (u, x) = (sdd, sd^2) by Fourier-Motzkin elimination; the
 * polygon is the box -2 g0 <= u <= 2 g0, 0 <= x <= vmax^2 clipped by them.
 * Here feasibility of a point is decided without any fsa function (the fsa
 * headers only supply the problem struct): E (3x4) and the right-hand side
 * U u + V x + Q are assembled from the problem's fields, a particular
 * solution comes from Eigen's complete orthogonal decomposition, the null
 * vector from FullPivLU::kernel(), and the friction rows give an interval of
 * the null-space coordinate lambda: feasible iff it is non-empty.
 *
 * Tests:
 *  - flat_level_pitch: docs/model.md §Closed forms, case 1 (and two asymmetric
 *    variants), u-range at x = 0 and x = vmax^2/2 to 1e-9, and the Eigen
 *    checker itself against the same closed form.
 *  - degenerate_detected: r_1 = r_2 (+ tiny offsets) is FSA_E_DEGENERATE,
 *    well-separated contacts are not (relative volume of E's rows computed
 *    here from its signed 3x3 minors).
 *  - random_polygons_vs_eigen: 5000 random cone/box problems; random points
 *    in the box plus points near every polygon vertex and on both sides of
 *    every edge; polygon membership must match the direct test for every
 *    point farther than BAND (normalised units) from the polygon boundary.
 *  - halfplanes_sound: every reported half-plane, at points violating it by
 *    more than BAND, is infeasible by the direct test.
 *  - vertices_feasible: every polygon vertex is feasible by the direct test
 *    with a force tolerance of 1e-6 m g0.
 *  - core_point_test_vs_eigen: fsa_plane_point_feasible against the direct
 *    test where the latter is unambiguous under +-1e-6 m g0.
 *
 * Normalised units: u / (2 g0) and x / vmax^2, so the box is [-1,1]x[0,1].
 * Random numbers: std::mt19937_64 (fully specified by the standard) mapped to
 * doubles by hand, so the problems are the same with every standard library.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

/* C++ and Eigen first: cmocka defines function-like macros (fail, ...)
 * that would clash with names in the standard library. */
#include <algorithm>
#include <chrono>
#include <limits>
#include <random>
#include <vector>

#include <Eigen/Dense>

extern "C" {
#include <cmocka.h>
#include "fsa/fsa.h"
#include "fsa/planes.h"
#include "fsa/polygon.h"
}
#include "support.h"

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
constexpr double G0 = FSA_G0;
constexpr double VMAX = 15.0;
constexpr double UBOX = 2.0 * FSA_G0;     // |sdd| bound of the box
constexpr double XMAX = VMAX * VMAX;      // sd^2 bound of the box
constexpr int N_PROBLEMS = 5000;
constexpr int N_RANDOM_PTS = 200;         // uniform in the box, per problem
constexpr int N_VERTEX_PTS = 4;           // near each polygon vertex
constexpr int N_EDGE_PTS = 4;             // across each polygon edge
constexpr int N_HP_PTS = 12;              // violating each half-plane
constexpr double BAND = 1e-6;             // normalised distance band
constexpr double CLIP_EPS = 1e-9;         // fsa_polygon_clip on-line tolerance
constexpr double TAU_REL = 1e-6;          // force tolerance / (m g0)
constexpr uint64_t SEED = 0x5eed2f5aULL;
constexpr int LABEL = 7;
constexpr int MAX_PRINT = 12;
const double INF = std::numeric_limits<double>::infinity();

/* ---------------------------------------------------------------- random */

struct Rng {
    std::mt19937_64 g;
    explicit Rng(uint64_t s) : g(s) {}
    double uni() { return static_cast<double>(g() >> 11) * (1.0 / 9007199254740992.0); }
    double uni(double lo, double hi) { return lo + (hi - lo) * uni(); }
    bool chance(double p) { return uni() < p; }
    double log_uni(double lo, double hi) { return lo * std::pow(hi / lo, uni()); }
};

fsa_vec2 v2(double a, double b)
{
    fsa_vec2 r;
    r.a = a;
    r.b = b;
    return r;
}
fsa_vec2 polar(double r, double ang) { return v2(r * std::cos(ang), r * std::sin(ang)); }
fsa_vec2 perp(fsa_vec2 p) { return v2(-p.b, p.a); }
fsa_vec2 add(fsa_vec2 p, fsa_vec2 q) { return v2(p.a + q.a, p.b + q.b); }
fsa_vec2 scale(fsa_vec2 p, double k) { return v2(p.a * k, p.b * k); }
double cross2(fsa_vec2 p, fsa_vec2 q) { return p.a * q.b - p.b * q.a; }

/*
 * A random planar problem. "Up" is +a (pitch-like) or +b (roll-like);
 * gravity g0 within +-60 deg of down (box problems: 20 % with a reduced
 * in-plane gravity, as in the yaw plane); contacts below the CG, 0.3..3 m
 * apart; contact normals within +-45 deg of up, d2 perpendicular (random
 * sign); mu in 0..1.2 with 3 % exactly 0.
 */
fsa_plane_problem random_problem(Rng &rng, fsa_friction fr)
{
    fsa_plane_problem pp;
    memset(&pp, 0, sizeof pp);
    pp.friction = fr;
    pp.mass_kg = rng.uni(50.0, 1000.0);
    pp.inertia_kgm2 = rng.chance(0.1) ? 0.0 : rng.uni(0.0, 200.0);
    const double up_ang = rng.chance(0.5) ? 0.0 : kPi / 2.0;
    const fsa_vec2 up = polar(1.0, up_ang);
    const fsa_vec2 along = perp(up);
    const double tmag = rng.chance(0.15) ? rng.uni(0.0, 0.1) : rng.uni(0.8, 1.0);
    pp.t = polar(tmag, rng.uni(0.0, 2.0 * kPi));
    pp.k = polar(rng.uni(0.0, 0.5), rng.uni(0.0, 2.0 * kPi));
    double gmag = G0;
    if (fr == FSA_FRICTION_BOX && rng.chance(0.2))
        gmag = G0 * rng.uni(0.0, 0.3);
    pp.g = polar(gmag, up_ang + kPi + rng.uni(-60.0, 60.0) * kDeg);
    if (rng.chance(0.1)) {
        pp.w_s = 0.0;
        pp.w_ss = 0.0;
    } else {
        pp.w_s = rng.uni(-0.5, 0.5);
        pp.w_ss = rng.uni(-0.5, 0.5);
    }
    const double h = rng.uni(0.2, 1.5);
    const double sep = rng.uni(0.3, 3.0);
    const double alpha = rng.uni(0.1, 0.9);
    const double s_i[2] = {sep * alpha, -sep * (1.0 - alpha)};
    const double g_k = G0 * rng.uni(0.5, 1.0);
    for (int i = 0; i < 2; ++i) {
        fsa_plane_contact &c = pp.contact[i];
        const double hi = h + rng.uni(-0.1, 0.1);
        c.r = add(scale(up, -hi), scale(along, s_i[i]));
        c.d1 = polar(1.0, up_ang + rng.uni(-45.0, 45.0) * kDeg);
        c.d2 = rng.chance(0.5) ? perp(c.d1) : scale(perp(c.d1), -1.0);
        if (fr == FSA_FRICTION_CONE) {
            c.mu2 = rng.chance(0.03) ? 0.0 : rng.uni(0.0, 1.2);
            c.mu1 = rng.uni(0.0, 1.2);  /* unused for a cone: must not matter */
            c.load_n = rng.uni(0.0, 1000.0); /* unused for a cone */
        } else {
            c.mu1 = rng.chance(0.03) ? 0.0 : rng.uni(0.0, 1.2);
            c.mu2 = rng.chance(0.03) ? 0.0 : rng.uni(0.0, 1.2);
            c.load_n = pp.mass_kg * g_k / 2.0;
        }
    }
    if (rng.chance(0.5)) {
        const fsa_plane_contact tmp = pp.contact[0];
        pp.contact[0] = pp.contact[1];
        pp.contact[1] = tmp;
    }
    return pp;
}

/* ------------------------------------------------------ the direct test */

/* Force-space feasibility of one planar problem, built only from the
 * problem's fields. phi = (phi_1, phi_2) in R^4, E phi = U u + V x + Q. */
struct Direct {
    typedef Eigen::Matrix<double, 3, 4> Mat34;
    Mat34 E;
    Eigen::Vector3d U, V, Q;
    Eigen::CompleteOrthogonalDecomposition<Mat34> cod;
    Eigen::Vector4d v;                 /* unit null vector (rank 3 only) */
    Eigen::Matrix<double, 8, 4> A;     /* friction rows A phi <= b */
    Eigen::Matrix<double, 8, 1> b;
    int nrows = 0;
    int rank = 0;
    double rel_vol = 0.0;              /* |minors| / (|E0||E1||E2|) */
    double mg = 0.0;                   /* m g0, the force scale */

    explicit Direct(const fsa_plane_problem &pp)
    {
        const double m = pp.mass_kg, I = pp.inertia_kgm2;
        for (int i = 0; i < 2; ++i) {
            const fsa_plane_contact &c = pp.contact[i];
            E(0, 2 * i) = c.d1.a;
            E(1, 2 * i) = c.d1.b;
            E(2, 2 * i) = cross2(c.r, c.d1);
            E(0, 2 * i + 1) = c.d2.a;
            E(1, 2 * i + 1) = c.d2.b;
            E(2, 2 * i + 1) = cross2(c.r, c.d2);
        }
        /* f1 + f2 = m (t u + k x - g);  r1 x f1 + r2 x f2 = I (w_s u + w_ss x) */
        U << m * pp.t.a, m * pp.t.b, I * pp.w_s;
        V << m * pp.k.a, m * pp.k.b, I * pp.w_ss;
        Q << -m * pp.g.a, -m * pp.g.b, 0.0;
        mg = m * G0;

        cod.compute(E);
        Eigen::FullPivLU<Mat34> lu(E);
        rank = static_cast<int>(lu.rank());
        v.setZero();
        if (rank == 3)
            v = lu.kernel().col(0).normalized();

        Eigen::Vector4d minors;
        for (int k = 0; k < 4; ++k) {
            Eigen::Matrix3d M;
            for (int c = 0, cc = 0; c < 4; ++c)
                if (c != k)
                    M.col(cc++) = E.col(c);
            minors(k) = ((k % 2) ? -1.0 : 1.0) * M.determinant();
        }
        const double den = E.row(0).norm() * E.row(1).norm() * E.row(2).norm();
        rel_vol = den > 0.0 ? minors.norm() / den : 0.0;

        A.setZero();
        b.setZero();
        for (int i = 0; i < 2; ++i) {
            const fsa_plane_contact &c = pp.contact[i];
            const int n = 2 * i, t = 2 * i + 1;
            if (pp.friction == FSA_FRICTION_CONE) {
                /* phi_n >= 0, |phi_t| <= mu2 phi_n */
                A(nrows, n) = -1.0;                         b(nrows++) = 0.0;
                A(nrows, t) = 1.0;  A(nrows, n) = -c.mu2;   b(nrows++) = 0.0;
                A(nrows, t) = -1.0; A(nrows, n) = -c.mu2;   b(nrows++) = 0.0;
            } else {
                /* |phi_1| <= mu1 N, |phi_2| <= mu2 N */
                A(nrows, n) = 1.0;  b(nrows++) = c.mu1 * c.load_n;
                A(nrows, n) = -1.0; b(nrows++) = c.mu1 * c.load_n;
                A(nrows, t) = 1.0;  b(nrows++) = c.mu2 * c.load_n;
                A(nrows, t) = -1.0; b(nrows++) = c.mu2 * c.load_n;
            }
        }
    }

    /* The lambda interval [lo, hi] at (u, x) with every friction row relaxed
     * by tol (newton; negative tightens). Returns 0 if some row with h = 0
     * is violated. */
    bool interval(double u, double x, double tol, double *lo_out, double *hi_out) const
    {
        const Eigen::Vector3d rhs = U * u + V * x + Q;
        const Eigen::Vector4d phi = cod.solve(rhs);
        double lo = -INF, hi = INF;
        for (int j = 0; j < nrows; ++j) {
            const double s = A.row(j).dot(phi) - b(j) - tol;
            const double h = A.row(j).dot(v);
            if (std::fabs(h) <= 1e-12 * A.row(j).norm()) {
                if (s > 0.0)
                    return false;
                continue;
            }
            const double bound = -s / h;
            if (h > 0.0)
                hi = std::min(hi, bound);
            else
                lo = std::max(lo, bound);
        }
        *lo_out = lo;
        *hi_out = hi;
        return true;
    }

    bool feasible(double u, double x, double tol) const
    {
        double lo, hi;
        return interval(u, x, tol, &lo, &hi) && lo <= hi;
    }

    double tau() const { return TAU_REL * mg; }
};

/* ----------------------------------------------------- polygon geometry */

double un_of(double u) { return u / UBOX; }
double xn_of(double x) { return x / XMAX; }

bool in_box_n(double un, double xn) { return un >= -1.0 && un <= 1.0 && xn >= 0.0 && xn <= 1.0; }

double seg_dist(double px, double py, double ax, double ay, double bx, double by)
{
    const double dx = bx - ax, dy = by - ay;
    const double l2 = dx * dx + dy * dy;
    double t = 0.0;
    if (l2 > 0.0)
        t = std::max(0.0, std::min(1.0, ((px - ax) * dx + (py - ay) * dy) / l2));
    return std::hypot(px - (ax + t * dx), py - (ay + t * dy));
}

/* Distance, in normalised units, from (u, x) to the polygon's boundary;
 * infinity for an empty polygon. */
double boundary_dist(const fsa_polygon &p, double u, double x)
{
    if (p.n <= 0)
        return INF;
    const double pu = un_of(u), px = xn_of(x);
    if (p.n == 1)
        return std::hypot(pu - un_of(p.u[0]), px - xn_of(p.x[0]));
    double d = INF;
    for (int i = 0; i < p.n; ++i) {
        const int j = (i + 1) % p.n;
        d = std::min(d, seg_dist(pu, px, un_of(p.u[i]), xn_of(p.x[i]), un_of(p.u[j]),
                                 xn_of(p.x[j])));
    }
    return d;
}

/* ------------------------------------------------------------ the cases */

struct Case {
    fsa_plane_problem pp;
    fsa_status st;
    int n_hp;
    int infeasible;
    fsa_halfplane hp[FSA_PLANE_MAX_HP];
    fsa_status poly_st;
    fsa_polygon poly;     /* the core's FSA (n = 0 when infeasible is set) */
    Direct d;
    explicit Case(const fsa_plane_problem &p) : pp(p), st(FSA_OK), n_hp(0), infeasible(0),
                                                poly_st(FSA_OK), d(p)
    {
        memset(hp, 0, sizeof hp);
        memset(&poly, 0, sizeof poly);
    }
};

struct Cases {
    std::vector<Case> c;
    double build_s = 0.0;
};

/* Generate the problems and run the core on them (once, shared by tests). */
const Cases &cases()
{
    static Cases all;
    static bool built = false;
    if (built)
        return all;
    built = true;
    const auto t0 = std::chrono::steady_clock::now();
    Rng rng(SEED);
    all.c.reserve(N_PROBLEMS);
    for (int i = 0; i < N_PROBLEMS; ++i) {
        const fsa_friction fr = (i % 2) ? FSA_FRICTION_BOX : FSA_FRICTION_CONE;
        all.c.emplace_back(random_problem(rng, fr));
        Case &k = all.c.back();
        k.n_hp = -1;
        k.infeasible = -1;
        k.st = fsa_plane_halfplanes(&k.pp, LABEL, k.hp, &k.n_hp, &k.infeasible);
        if (k.st != FSA_OK)
            continue;
        k.poly_st = fsa_polygon_box(&k.poly, -UBOX, UBOX, 0.0, XMAX);
        for (int j = 0; j < k.n_hp && j < FSA_PLANE_MAX_HP && k.poly_st == FSA_OK; ++j)
            k.poly_st = fsa_polygon_clip(&k.poly, &k.hp[j], CLIP_EPS);
        if (k.infeasible == 1)
            k.poly.n = 0;
    }
    all.build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return all;
}

const char *fr_name(fsa_friction f) { return f == FSA_FRICTION_CONE ? "cone" : "box"; }

void print_problem(const fsa_plane_problem &pp)
{
    printf("    %s m=%.17g I=%.17g t=(%.17g,%.17g) k=(%.17g,%.17g) g=(%.17g,%.17g)"
           " w_s=%.17g w_ss=%.17g\n",
           fr_name(pp.friction), pp.mass_kg, pp.inertia_kgm2, pp.t.a, pp.t.b, pp.k.a, pp.k.b,
           pp.g.a, pp.g.b, pp.w_s, pp.w_ss);
    for (int i = 0; i < 2; ++i) {
        const fsa_plane_contact &c = pp.contact[i];
        printf("    c%d r=(%.17g,%.17g) d1=(%.17g,%.17g) d2=(%.17g,%.17g) mu1=%.17g mu2=%.17g"
               " N=%.17g\n",
               i, c.r.a, c.r.b, c.d1.a, c.d1.b, c.d2.a, c.d2.b, c.mu1, c.mu2, c.load_n);
    }
}

void print_case(const Case &k)
{
    print_problem(k.pp);
    printf("    status=%d n_hp=%d infeasible=%d rel_vol=%.3g eigen_rank=%d\n", (int)k.st, k.n_hp,
           k.infeasible, k.d.rel_vol, k.d.rank);
    for (int j = 0; j < k.n_hp && j < FSA_PLANE_MAX_HP; ++j)
        printf("    hp[%d] %.17g u + %.17g x + %.17g <= 0\n", j, k.hp[j].a, k.hp[j].b, k.hp[j].c);
    printf("    polygon n=%d:", k.poly.n);
    for (int i = 0; i < k.poly.n; ++i)
        printf(" (%.12g,%.12g)", k.poly.u[i], k.poly.x[i]);
    printf("\n");
}

/* ----------------------------------------------------- main comparison */

struct Counts {
    long problems = 0, degenerate = 0, false_degenerate = 0, bad_status = 0, contract = 0;
    long rank_mismatch = 0, empty = 0, infeasible_flag = 0;
    long checked = 0, inside = 0, outside = 0, in_band = 0, ambiguous = 0;
    long mismatch = 0, core_in_direct_out = 0, core_out_direct_in = 0;
    long pts_random = 0, pts_vertex = 0, pts_edge = 0;
    int max_hp[2] = {0, 0};
    double worst_mismatch_dist = 0.0;
};

void check_point(const Case &k, int idx, double u, double x, const char *kind, Counts &n)
{
    const bool core_in = k.poly.n > 0 && fsa_polygon_contains(&k.poly, u, x, 0.0) == 1;
    const double dist = boundary_dist(k.poly, u, x);
    if (dist <= BAND) {
        ++n.in_band;
        return;
    }
    const bool direct = k.d.feasible(u, x, 0.0);
    const bool loose = k.d.feasible(u, x, k.d.tau());
    const bool tight = k.d.feasible(u, x, -k.d.tau());
    ++n.checked;
    if (loose != tight)
        ++n.ambiguous;
    if (direct)
        ++n.inside;
    else
        ++n.outside;
    if (direct != core_in) {
        ++n.mismatch;
        if (core_in)
            ++n.core_in_direct_out;
        else
            ++n.core_out_direct_in;
        n.worst_mismatch_dist = std::max(n.worst_mismatch_dist, std::min(dist, 1e300));
        if (n.mismatch <= MAX_PRINT) {
            printf("  MISMATCH problem %d (%s point) u=%.17g x=%.17g: core %s, direct %s"
                   " (+tau %d, -tau %d), boundary dist %.3g (normalised)\n",
                   idx, kind, u, x, core_in ? "inside" : "outside",
                   direct ? "feasible" : "infeasible", (int)loose, (int)tight, dist);
            print_case(k);
        }
    }
}

Counts run_comparison()
{
    const Cases &all = cases();
    Counts n;
    Rng rng(SEED ^ 0xa5a5a5a5ULL);
    for (int idx = 0; idx < static_cast<int>(all.c.size()); ++idx) {
        const Case &k = all.c[static_cast<size_t>(idx)];
        ++n.problems;
        if (k.st == FSA_E_DEGENERATE) {
            ++n.degenerate;
            if (k.d.rel_vol > 1e-6) {
                ++n.false_degenerate;
                if (n.false_degenerate <= MAX_PRINT) {
                    printf("  FALSE DEGENERATE problem %d: rel_vol %.3g\n", idx, k.d.rel_vol);
                    print_problem(k.pp);
                }
            }
            continue;
        }
        if (k.st != FSA_OK || k.poly_st != FSA_OK) {
            ++n.bad_status;
            if (n.bad_status <= MAX_PRINT)
                printf("  BAD STATUS problem %d: halfplanes %d, polygon %d\n", idx, (int)k.st,
                       (int)k.poly_st);
            continue;
        }
        /* Output contract of fsa_plane_halfplanes. */
        bool ok = k.n_hp >= 0 && k.n_hp <= FSA_PLANE_MAX_HP &&
                  (k.infeasible == 0 || k.infeasible == 1);
        for (int j = 0; ok && j < k.n_hp; ++j)
            ok = k.hp[j].label == LABEL && std::fabs(std::hypot(k.hp[j].a, k.hp[j].b) - 1.0) < 1e-9;
        if (!ok) {
            ++n.contract;
            if (n.contract <= MAX_PRINT) {
                printf("  CONTRACT problem %d: n_hp %d, infeasible %d, labels/normalisation\n",
                       idx, k.n_hp, k.infeasible);
                print_case(k);
            }
            continue;
        }
        if (k.d.rank != 3) {
            ++n.rank_mismatch;
            if (n.rank_mismatch <= MAX_PRINT) {
                printf("  RANK problem %d: core OK but Eigen rank %d (rel_vol %.3g)\n", idx,
                       k.d.rank, k.d.rel_vol);
                print_problem(k.pp);
            }
            continue;
        }
        const int fi = k.pp.friction == FSA_FRICTION_CONE ? 0 : 1;
        n.max_hp[fi] = std::max(n.max_hp[fi], k.n_hp);
        if (k.infeasible == 1)
            ++n.infeasible_flag;
        if (k.poly.n == 0)
            ++n.empty;

        for (int s = 0; s < N_RANDOM_PTS; ++s) {
            ++n.pts_random;
            check_point(k, idx, rng.uni(-UBOX, UBOX), rng.uni(0.0, XMAX), "random", n);
        }
        const fsa_polygon &p = k.poly;
        for (int i = 0; i < p.n; ++i) {
            for (int s = 0; s < N_VERTEX_PTS; ++s) {
                const double r = rng.log_uni(1e-8, 1e-2), th = rng.uni(0.0, 2.0 * kPi);
                const double un = un_of(p.u[i]) + r * std::cos(th);
                const double xn = xn_of(p.x[i]) + r * std::sin(th);
                if (!in_box_n(un, xn))
                    continue;
                ++n.pts_vertex;
                check_point(k, idx, un * UBOX, xn * XMAX, "vertex", n);
            }
        }
        for (int i = 0; p.n >= 2 && i < p.n; ++i) {
            const int j = (i + 1) % p.n;
            const double au = un_of(p.u[i]), ax = xn_of(p.x[i]);
            const double du = un_of(p.u[j]) - au, dx = xn_of(p.x[j]) - ax;
            const double len = std::hypot(du, dx);
            if (!(len > 1e-9))
                continue;
            const double nu = dx / len, nx = -du / len; /* outward for CCW */
            for (int s = 0; s < N_EDGE_PTS; ++s) {
                const double t = rng.uni(0.0, 1.0);
                const double off = ((s % 2) ? -1.0 : 1.0) * rng.log_uni(1e-8, 1e-1);
                const double un = au + t * du + off * nu, xn = ax + t * dx + off * nx;
                if (!in_box_n(un, xn))
                    continue;
                ++n.pts_edge;
                check_point(k, idx, un * UBOX, xn * XMAX, "edge", n);
            }
        }
    }
    return n;
}

/* ---------------------------------------------------------------- tests */

void random_polygons_vs_eigen(void **state)
{
    (void)state;
    const auto t0 = std::chrono::steady_clock::now();
    const Cases &all = cases();
    const Counts n = run_comparison();
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    printf("crosscheck: problems %ld (cone %ld, box %ld), degenerate %ld (false %ld),"
           " bad status %ld, contract %ld, eigen rank mismatch %ld\n",
           n.problems, (n.problems + 1) / 2, n.problems / 2, n.degenerate, n.false_degenerate,
           n.bad_status, n.contract, n.rank_mismatch);
    printf("crosscheck: empty FSA %ld (infeasible flag %ld), max half-planes cone %d box %d\n",
           n.empty, n.infeasible_flag, n.max_hp[0], n.max_hp[1]);
    printf("crosscheck: points generated random %ld, near vertices %ld, across edges %ld\n",
           n.pts_random, n.pts_vertex, n.pts_edge);
    printf("crosscheck: points checked %ld: inside %ld, outside %ld; in-band skipped %ld"
           " (band %g normalised); direct ambiguous under +-%g m g0: %ld\n",
           n.checked, n.inside, n.outside, n.in_band, BAND, TAU_REL, n.ambiguous);
    printf("crosscheck: disagreements %ld (core inside/direct infeasible %ld, core outside/"
           "direct feasible %ld, largest boundary distance %.3g; 1e300 = core polygon empty)\n",
           n.mismatch, n.core_in_direct_out, n.core_out_direct_in, n.worst_mismatch_dist);
    printf("crosscheck: time %.3f s (core build of all problems %.3f s)\n", secs, all.build_s);
    assert_int_equal(n.bad_status, 0);
    assert_int_equal(n.contract, 0);
    assert_int_equal(n.false_degenerate, 0);
    assert_int_equal(n.rank_mismatch, 0);
    assert_int_equal(n.mismatch, 0);
    assert_true(n.checked > 100L * N_PROBLEMS);
    assert_true(n.inside > 1000 && n.outside > 1000);
}

struct SoundCounts {
    long halfplanes = 0, points = 0, near_points = 0, fail = 0, unreachable = 0;
};

/* Normalised signed distance of (u, x) from the line of h (> 0 violates). */
double hp_dist_n(const fsa_halfplane &h, double u, double x)
{
    const double den = std::hypot(h.a * UBOX, h.b * XMAX);
    return den > 0.0 ? (h.a * u + h.b * x + h.c) / den : -INF;
}

void check_violating(const Case &k, int idx, int j, double u, double x, SoundCounts &n)
{
    ++n.points;
    if (!k.d.feasible(u, x, 0.0))
        return;
    ++n.fail;
    if (n.fail <= MAX_PRINT) {
        printf("  UNSOUND problem %d hp[%d]: u=%.17g x=%.17g violates it by %.3g (normalised)"
               " but is feasible (+tau %d, -tau %d)\n",
               idx, j, u, x, hp_dist_n(k.hp[j], u, x), (int)k.d.feasible(u, x, k.d.tau()),
               (int)k.d.feasible(u, x, -k.d.tau()));
        print_case(k);
    }
}

void halfplanes_sound(void **state)
{
    (void)state;
    const auto t0 = std::chrono::steady_clock::now();
    const Cases &all = cases();
    SoundCounts n;
    Rng rng(SEED ^ 0x3c3c3c3cULL);
    for (int idx = 0; idx < static_cast<int>(all.c.size()); ++idx) {
        const Case &k = all.c[static_cast<size_t>(idx)];
        if (k.st != FSA_OK || k.d.rank != 3 || k.n_hp < 0 || k.n_hp > FSA_PLANE_MAX_HP)
            continue;
        for (int j = 0; j < k.n_hp; ++j) {
            const fsa_halfplane &h = k.hp[j];
            ++n.halfplanes;
            int got = 0;
            /* Uniform points of the box beyond the band. */
            for (int tries = 0; tries < 8 * N_HP_PTS && got < N_HP_PTS; ++tries) {
                const double u = rng.uni(-UBOX, UBOX), x = rng.uni(0.0, XMAX);
                if (hp_dist_n(h, u, x) > BAND) {
                    ++got;
                    check_violating(k, idx, j, u, x, n);
                }
            }
            /* Points just beyond the line: foot of a random box point plus a
             * small outward offset. */
            const double den = std::hypot(h.a * UBOX, h.b * XMAX);
            if (!(den > 0.0))
                continue;
            const double nu = h.a * UBOX / den, nx = h.b * XMAX / den; /* outward, normalised */
            for (int s = 0; s < N_HP_PTS; ++s) {
                const double pu = rng.uni(-1.0, 1.0), px = rng.uni(0.0, 1.0);
                const double dd = hp_dist_n(h, pu * UBOX, px * XMAX);
                const double off = rng.log_uni(2.0 * BAND, 1e-2);
                const double un = pu + (off - dd) * nu, xn = px + (off - dd) * nx;
                if (!in_box_n(un, xn) || !(hp_dist_n(h, un * UBOX, xn * XMAX) > BAND))
                    continue;
                ++got;
                ++n.near_points;
                check_violating(k, idx, j, un * UBOX, xn * XMAX, n);
            }
            if (got == 0)
                ++n.unreachable;
        }
    }
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    printf("soundness: half-planes %ld (%ld with no violating point in the box), violating points"
           " %ld (%ld within 1e-2 of the line), feasible anyway %ld, time %.3f s\n",
           n.halfplanes, n.unreachable, n.points, n.near_points, n.fail, secs);
    assert_int_equal(n.fail, 0);
    assert_true(n.points > 1000);
}

void vertices_feasible(void **state)
{
    (void)state;
    const Cases &all = cases();
    long vertices = 0, fail = 0, polygons = 0;
    double worst = 0.0;  /* largest tightening (in units of m g0) still feasible */
    for (int idx = 0; idx < static_cast<int>(all.c.size()); ++idx) {
        const Case &k = all.c[static_cast<size_t>(idx)];
        if (k.st != FSA_OK || k.poly_st != FSA_OK || k.d.rank != 3 || k.poly.n == 0)
            continue;
        ++polygons;
        for (int i = 0; i < k.poly.n; ++i) {
            ++vertices;
            const double u = k.poly.u[i], x = k.poly.x[i];
            if (k.d.feasible(u, x, k.d.tau())) {
                /* Smallest relaxation that makes it feasible, by bisection
                 * (information only). */
                double lo = 0.0, hi = k.d.tau();
                if (!k.d.feasible(u, x, 0.0)) {
                    for (int it = 0; it < 40; ++it) {
                        const double mid = 0.5 * (lo + hi);
                        if (k.d.feasible(u, x, mid))
                            hi = mid;
                        else
                            lo = mid;
                    }
                    worst = std::max(worst, hi / k.d.mg);
                }
                continue;
            }
            ++fail;
            if (fail <= MAX_PRINT) {
                printf("  VERTEX problem %d vertex %d (%.17g, %.17g) infeasible with tol %g N\n",
                       idx, i, u, x, k.d.tau());
                print_case(k);
            }
        }
    }
    printf("vertices: polygons %ld, vertices %ld, infeasible beyond %g m g0: %ld; largest"
           " relaxation needed %.3g m g0\n",
           polygons, vertices, TAU_REL, fail, worst);
    assert_int_equal(fail, 0);
    assert_true(vertices > 1000);
}

void core_point_test_vs_eigen(void **state)
{
    (void)state;
    const Cases &all = cases();
    Rng rng(SEED ^ 0x0f0f0f0fULL);
    long checked = 0, ambiguous = 0, mismatch = 0, errors = 0;
    for (int idx = 0; idx < static_cast<int>(all.c.size()); idx += 5) {
        const Case &k = all.c[static_cast<size_t>(idx)];
        if (k.st != FSA_OK || k.d.rank != 3)
            continue;
        for (int s = 0; s < 40; ++s) {
            const double u = rng.uni(-UBOX, UBOX), x = rng.uni(0.0, XMAX);
            const bool loose = k.d.feasible(u, x, k.d.tau());
            const bool tight = k.d.feasible(u, x, -k.d.tau());
            if (loose != tight) {
                ++ambiguous;
                continue;
            }
            ++checked;
            int core = -1;
            if (fsa_plane_point_feasible(&k.pp, u, x, 0.0, &core) != FSA_OK) {
                ++errors;
                continue;
            }
            if ((core == 1) != loose) {
                ++mismatch;
                if (mismatch <= MAX_PRINT) {
                    printf("  POINT problem %d u=%.17g x=%.17g: core point test %d, direct %d\n",
                           idx, u, x, core, (int)loose);
                    print_case(k);
                }
            }
        }
    }
    printf("point test: checked %ld, ambiguous skipped %ld, disagreements %ld, errors %ld\n",
           checked, ambiguous, mismatch, errors);
    assert_int_equal(errors, 0);
    assert_int_equal(mismatch, 0);
}

/* docs/model.md §Closed forms, case 1 in the pitch plane, axes (e_z, e_x). */
fsa_plane_problem flat_pitch(double m, double Iyy, double a, double b, double h, double mu)
{
    fsa_plane_problem pp;
    memset(&pp, 0, sizeof pp);
    pp.mass_kg = m;
    pp.inertia_kgm2 = Iyy;
    pp.t = v2(0.0, 1.0);
    pp.k = v2(0.0, 0.0);
    pp.g = v2(-G0, 0.0);
    pp.friction = FSA_FRICTION_CONE;
    const fsa_vec2 r[2] = {v2(-h, a), v2(-h, -b)}; /* front, rear */
    for (int i = 0; i < 2; ++i) {
        pp.contact[i].r = r[i];
        pp.contact[i].d1 = v2(1.0, 0.0);
        pp.contact[i].d2 = v2(0.0, 1.0);
        pp.contact[i].mu1 = mu;
        pp.contact[i].mu2 = mu;
    }
    return pp;
}

void flat_level_pitch(void **state)
{
    (void)state;
    struct {
        double a, b, h, mu;
    } const cfg[] = {{0.8, 0.8, 0.6, 0.8}, {0.5, 1.1, 0.6, 1.0}, {1.1, 0.5, 0.6, 1.0},
                     {0.8, 0.8, 0.6, 1.5}};
    for (const auto &c : cfg) {
        const fsa_plane_problem pp = flat_pitch(300.0, 80.0, c.a, c.b, c.h, c.mu);
        const double want_lo = -G0 * std::min(c.mu, c.a / c.h);
        const double want_hi = G0 * std::min(c.mu, c.b / c.h);

        /* The checker itself against the closed form. */
        const Direct d(pp);
        assert_int_equal(d.rank, 3);
        for (double x : {0.0, 0.5 * XMAX}) {
            assert_true(d.feasible(want_lo + 1e-7, x, 0.0));
            assert_false(d.feasible(want_lo - 1e-7, x, 0.0));
            assert_true(d.feasible(want_hi - 1e-7, x, 0.0));
            assert_false(d.feasible(want_hi + 1e-7, x, 0.0));
            assert_true(d.feasible(0.0, x, 0.0));
        }

        fsa_halfplane hp[FSA_PLANE_MAX_HP];
        int n_hp = -1, infeasible = -1;
        assert_int_equal(fsa_plane_halfplanes(&pp, LABEL, hp, &n_hp, &infeasible), FSA_OK);
        assert_int_equal(infeasible, 0);
        assert_true(n_hp >= 2 && n_hp <= FSA_PLANE_MAX_HP);
        fsa_polygon poly;
        assert_int_equal(fsa_polygon_box(&poly, -UBOX, UBOX, 0.0, XMAX), FSA_OK);
        for (int j = 0; j < n_hp; ++j)
            assert_int_equal(fsa_polygon_clip(&poly, &hp[j], CLIP_EPS), FSA_OK);
        for (double x : {0.0, 0.5 * XMAX, XMAX}) {
            double lo = 0.0, hi = 0.0;
            assert_int_equal(fsa_polygon_u_range_at(&poly, x, 1e-9, &lo, &hi), 1);
            printf("flat pitch a=%g b=%g h=%g mu=%g x=%g: u in [%.15g, %.15g], want [%.15g, %.15g]\n",
                   c.a, c.b, c.h, c.mu, x, lo, hi, want_lo, want_hi);
            assert_close_abs(lo, want_lo, 1e-9);
            assert_close_abs(hi, want_hi, 1e-9);
        }
    }
}

void degenerate_detected(void **state)
{
    (void)state;
    Rng rng(SEED ^ 0x77ULL);
    long checked = 0;
    for (int rep = 0; rep < 40; ++rep) {
        const fsa_friction fr = (rep % 2) ? FSA_FRICTION_BOX : FSA_FRICTION_CONE;
        fsa_plane_problem pp = random_problem(rng, fr);
        const fsa_vec2 dir = polar(1.0, rng.uni(0.0, 2.0 * kPi));
        for (double delta : {0.0, 1e-14, 1e-12, 1e-6, 1e-3, 0.3}) {
            pp.contact[1].r = add(pp.contact[0].r, scale(dir, delta));
            const Direct d(pp);
            fsa_halfplane hp[FSA_PLANE_MAX_HP];
            int n_hp = -1, infeasible = -1;
            const fsa_status st = fsa_plane_halfplanes(&pp, LABEL, hp, &n_hp, &infeasible);
            if (d.rel_vol < 0.1 * FSA_RANK_TOL) {
                ++checked;
                if (st != FSA_E_DEGENERATE)
                    printf("  degenerate: delta %g rel_vol %.3g -> status %d\n", delta,
                           d.rel_vol, (int)st);
                assert_int_equal(st, FSA_E_DEGENERATE);
            } else if (d.rel_vol > 10.0 * FSA_RANK_TOL) {
                ++checked;
                if (st != FSA_OK)
                    printf("  degenerate: delta %g rel_vol %.3g -> status %d\n", delta,
                           d.rel_vol, (int)st);
                assert_int_equal(st, FSA_OK);
            }
        }
    }
    printf("degenerate: %ld rank checks agree with FSA_RANK_TOL\n", checked);
}

} // namespace

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(flat_level_pitch),
        cmocka_unit_test(degenerate_detected),
        cmocka_unit_test(random_polygons_vs_eigen),
        cmocka_unit_test(halfplanes_sound),
        cmocka_unit_test(vertices_feasible),
        cmocka_unit_test(core_point_test_vs_eigen),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
