/*
 * The exact 3-D FSA (include/fsa/exact3d.h) against brute-force vertex
 * enumeration, written here with Eigen and no fsa function: the fsa
 * headers only supply the problem struct that both sides read.
 *
 * The brute force states the model in its other form (H-representation,
 * physical units, forces in newton): unknowns y = (u, x, f_1, ..., f_nc),
 * the six Newton-Euler rows (exact3d.h) as equalities, and as
 * inequalities the pyramid faces
 *   circumscribed: cos(th_j) F_l/mu_x + sin(th_j) F_w/mu_y <= N,
 *   inscribed:     cos(th_j + pi/n) F_l/mu_x + sin(th_j + pi/n) F_w/mu_y
 *                  <= cos(pi/n) N,          th_j = 2 pi j / n,
 * (N >= 0 follows from them: the face rows sum to -n N resp.
 * -n cos(pi/n) N), and the box |u| <= sdd_box, 0 <= x <= v_max^2. The
 * core writes the pyramids by their edge rays and solves LPs; here
 * y = y0 + Z w over the null space Z of the equalities (Eigen FullPivLU),
 * every choice of dim(w) inequality rows is solved as a linear system, the
 * feasible solutions are the polytope's vertices, and their (u, x) span
 * the FSA (the projection of a polytope is the hull of the projected
 * vertices). Compared, in DIRS directions d: the support value
 * max d . (u, x) of the brute-force vertex set, of the core's polygon
 * (fsa_x3_eval), and of the core's LP asked directly (fsa_x3_lp_setup,
 * fsa_lp_solve, then fsa_lp_reoptimize around the circle), plus emptiness.
 *
 * Random problems (a fully specified splitmix64 generator, so the same
 * everywhere): three contacts with 4-sided pyramids (2000, and 1000
 * harsh ones: gravity up to 57 deg off, friction from 0.05), three with 8
 * sides (150), four with 4 sides (60); vehicle-like geometry with noise,
 * tilted normals and gravity, random t, k, W_s, W_ss, either pyramid, the
 * gyroscopic term on or off. The sanitizer build checks the first eighth.
 *
 * Also ordering_random: inscribed-4 <= inscribed-8 <= circumscribed-8 <=
 * circumscribed-4 on 2000 random problems (support values, DSM, SSM).
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <algorithm>
#include <vector>

#include <Eigen/Dense>

extern "C" {
#include <cmocka.h>
#include "fsa/exact3d.h"
#include "fsa/lp.h"
}
#include "support.h"

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int DIRS = 48;
constexpr double SUPPORT_TOL = 1e-6;   // support values, (u, x) units
constexpr double FEAS_REL = 1e-9;      // brute-force row tolerance, relative
constexpr double DET_REL = 1e-10;      // |det| / prod |rows| below this: singular
/* The sanitizer build (make SANITIZE=1) runs Eigen's small loops some 20
 * times slower: it checks an eighth of the problems (the same first ones). */
#if defined(__SANITIZE_ADDRESS__)
constexpr int SHARE = 8;
#else
constexpr int SHARE = 1;
#endif

/* splitmix64 (Steele, Lea, Flood 2014): fully specified, tiny. */
struct Mix {
    uint64_t s;
    explicit Mix(uint64_t seed) : s(seed) {}
    uint64_t next()
    {
        uint64_t z = (s += 0x9e3779b97f4a7c15ULL);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
        return z ^ (z >> 31);
    }
    double in(double lo, double hi) { return lo + (hi - lo) * (double)(next() >> 11) * 0x1.0p-53; }
    bool coin(double p) { return in(0.0, 1.0) < p; }
};

typedef Eigen::Vector3d V3;

V3 ev(fsa_vec3 p) { return V3(p.x, p.y, p.z); }
fsa_vec3 fv(const V3 &p) { return fsa_v3(p.x(), p.y(), p.z()); }

/* A unit vector within max_tilt of axis. */
V3 tilted(Mix &r, const V3 &axis, double max_tilt)
{
    V3 q(r.in(-1, 1), r.in(-1, 1), r.in(-1, 1));
    V3 side = (q - q.dot(axis) * axis);
    if (side.norm() < 1e-6)
        side = axis.unitOrthogonal();
    return (std::cos(r.in(0, max_tilt)) * axis + std::sin(r.in(0, max_tilt)) * side.normalized())
        .normalized();
}

V3 rand_vec(Mix &r, double mag) { return V3(r.in(-mag, mag), r.in(-mag, mag), r.in(-mag, mag)); }

/* A vehicle-like random problem with nc = 3 (tricycle) or 4 contacts;
 * harsh: gravity up to 57 deg off the body's down and friction from 0.05,
 * so that many FSAs are thin or empty. */
fsa_x3_problem random_problem(Mix &r, int nc, bool harsh)
{
    fsa_x3_problem p;
    memset(&p, 0, sizeof p);
    p.mass_kg = r.in(100, 600);
    p.inertia_kgm2 = fsa_v3(r.in(10, 150), r.in(10, 150), r.in(10, 150));
    p.mu_x = r.in(harsh ? 0.05 : 0.2, 1.3);
    p.mu_y = r.in(harsh ? 0.05 : 0.2, 1.3);
    p.v_max_mps = r.in(3, 15);
    p.t = fv(tilted(r, V3(1, 0, 0), 0.3));
    p.k = fv(rand_vec(r, 0.25));
    p.g = fv(FSA_G0 * tilted(r, V3(0, 0, -1), harsh ? 1.0 : 0.45));
    p.w_s = fv(rand_vec(r, 0.25));
    p.w_ss = fv(r.coin(0.3) ? V3(0, 0, 0) : rand_vec(r, 0.1));
    const double a = r.in(0.4, 1.2), b = r.in(0.4, 1.2), half_t = r.in(0.4, 0.8), h = r.in(0.3, 0.9);
    const double xs[4] = {a, -b, -b, a}, ys[4] = {0.0, half_t, -half_t, 0.0};
    p.n_contacts = nc;
    for (int i = 0; i < nc; ++i) {
        double y = ys[i];
        if (nc == 4 && (i == 0 || i == 3))
            y = i == 0 ? half_t : -half_t;
        p.contact[i].r = fv(V3(xs[i], y, -h) + rand_vec(r, 0.08));
        p.contact[i].n = fv(tilted(r, V3(0, 0, 1), 0.35));
    }
    return p;
}

/* The H-form of the model and its vertex enumeration. */
struct Brute {
    int ny = 0, k = 0;
    Eigen::MatrixXd G;      // inequalities G y <= h
    Eigen::VectorXd h, y0;
    Eigen::MatrixXd Z;      // null space of the equalities
    std::vector<Eigen::Vector2d> verts; // (u, x) of the polytope's vertices
    long systems = 0;

    Brute(const fsa_x3_problem &p, const fsa_x3_options &o)
    {
        const int nc = p.n_contacts;
        ny = 2 + 3 * nc;
        const V3 I = ev(p.inertia_kgm2), ws = ev(p.w_s), wss = ev(p.w_ss);
        const double m = p.mass_kg;
        Eigen::MatrixXd A = Eigen::MatrixXd::Zero(6, ny);
        Eigen::VectorXd beq = Eigen::VectorXd::Zero(6);
        V3 Iws = I.cwiseProduct(ws), mx = I.cwiseProduct(wss);
        if (o.gyroscopic)
            mx += ws.cross(Iws);
        A.block<3, 1>(0, 0) = -m * ev(p.t);
        A.block<3, 1>(0, 1) = -m * ev(p.k);
        A.block<3, 1>(3, 0) = -Iws;
        A.block<3, 1>(3, 1) = -mx;
        beq.head<3>() = -m * ev(p.g);
        for (int i = 0; i < nc; ++i) {
            const V3 ri = ev(p.contact[i].r);
            A.block<3, 3>(0, 2 + 3 * i) = Eigen::Matrix3d::Identity();
            // r x f = [r]_x f
            Eigen::Matrix3d rx;
            rx << 0, -ri.z(), ri.y(), ri.z(), 0, -ri.x(), -ri.y(), ri.x(), 0;
            A.block<3, 3>(3, 2 + 3 * i) = rx;
        }
        Eigen::FullPivLU<Eigen::MatrixXd> lu(A);
        Z = lu.kernel();
        y0 = lu.solve(beq);
        k = (int)Z.cols();
        build_rows(p, o);
    }

    void build_rows(const fsa_x3_problem &p, const fsa_x3_options &o)
    {
        const int nc = p.n_contacts, n = o.sides;
        const int rows = nc * n + 4;
        G = Eigen::MatrixXd::Zero(rows, ny);
        h = Eigen::VectorXd::Zero(rows);
        int row = 0;
        for (int i = 0; i < nc; ++i) {
            const V3 nn = ev(p.contact[i].n).normalized();
            const V3 l = (V3(1, 0, 0) - nn.x() * nn).normalized();
            const V3 w = nn.cross(l);
            const double shift = o.pyramid == FSA_X3_INSCRIBED ? kPi / n : 0.0;
            const double reach = o.pyramid == FSA_X3_INSCRIBED ? std::cos(kPi / n) : 1.0;
            for (int j = 0; j < n; ++j, ++row) {
                const double th = 2.0 * kPi * j / n + shift;
                const V3 face = std::cos(th) / p.mu_x * l + std::sin(th) / p.mu_y * w - reach * nn;
                G.block<1, 3>(row, 2 + 3 * i) = face.transpose();
            }
        }
        const double vm2 = p.v_max_mps * p.v_max_mps;
        G(row, 0) = 1;   h(row++) = o.sdd_box_mps2;
        G(row, 0) = -1;  h(row++) = o.sdd_box_mps2;
        G(row, 1) = 1;   h(row++) = vm2;
        G(row, 1) = -1;  h(row++) = 0.0;
    }

    /* Every subset of K rows (K = dim w): solve, keep the feasible points.
     * Fixed-size matrices: no allocation in the loop. */
    template <int K> void enumerate_k()
    {
        typedef Eigen::Matrix<double, K, K> MK;
        typedef Eigen::Matrix<double, K, 1> VK;
        const int R = (int)G.rows();
        const Eigen::Matrix<double, Eigen::Dynamic, K> GZ = G * Z;
        const Eigen::VectorXd rhs = h - G * y0;
        Eigen::VectorXd tol(R);
        const double yscale = std::max(1.0, y0.cwiseAbs().maxCoeff());
        for (int i = 0; i < R; ++i)
            tol(i) = FEAS_REL * (G.row(i).cwiseAbs().sum() * 10.0 * yscale + std::fabs(h(i)));
        int idx[K];
        for (int i = 0; i < K; ++i)
            idx[i] = i;
        MK M;
        VK c;
        Eigen::PartialPivLU<MK> lu;
        for (;;) {
            double prod = 1.0;
            for (int i = 0; i < K; ++i) {
                M.row(i) = GZ.row(idx[i]);
                c(i) = rhs(idx[i]);
                prod *= M.row(i).norm();
            }
            ++systems;
            lu.compute(M);
            if (prod > 0.0 && std::fabs(lu.determinant()) > DET_REL * prod) {
                const VK w = lu.solve(c);
                bool ok = true;
                for (int i = 0; i < R && ok; ++i)
                    ok = GZ.row(i).dot(w) - rhs(i) <= tol(i);
                if (ok) {
                    const Eigen::Vector2d ux = y0.head<2>() + Z.topRows<2>() * w;
                    verts.push_back(ux);
                }
            }
            int i = K - 1;
            while (i >= 0 && idx[i] == R - K + i)
                --i;
            if (i < 0)
                break;
            ++idx[i];
            for (int j = i + 1; j < K; ++j)
                idx[j] = idx[j - 1] + 1;
        }
    }

    void enumerate()
    {
        if (k == 5)
            enumerate_k<5>();
        else if (k == 8)
            enumerate_k<8>();
        else
            fail_msg("no enumeration for dim w = %d", k);
    }

    double support(double du, double dx) const
    {
        double best = -INFINITY;
        for (const auto &v : verts)
            best = std::max(best, du * v(0) + dx * v(1));
        return best;
    }
};

double poly_support(const fsa_polygon &p, double du, double dx)
{
    double best = -INFINITY;
    for (int i = 0; i < p.n; ++i)
        best = std::max(best, du * p.u[i] + dx * p.x[i]);
    return best;
}

struct Tally {
    int problems = 0, empty = 0, compared = 0, mismatched_empty = 0, verts = 0;
    double max_dev_poly = 0.0, max_dev_lp = 0.0;
    long systems = 0, lps = 0;
};

fsa_lp g_lp; // large: not on the stack
fsa_x3_work g_work;

/* One problem: the polygon, the LP sampled directly, the brute force. */
void check_problem(const fsa_x3_problem &p, const fsa_x3_options &o, Tally &t)
{
    fsa_x3_result res;
    assert_int_equal(fsa_x3_eval(&p, &o, &g_work, &res), FSA_OK);
    assert_true(res.converged && res.gap <= o.tol);
    Brute br(p, o);
    assert_int_equal(br.k, 2 + 3 * p.n_contacts - 6);
    br.enumerate();
    ++t.problems;
    t.systems += br.systems;
    t.lps += res.n_lp;
    const bool brute_empty = br.verts.empty();
    if (brute_empty != (res.poly.n == 0)) {
        ++t.mismatched_empty;
        print_error("problem %d: brute %s, core %d vertices\n", t.problems,
                    brute_empty ? "empty" : "non-empty", res.poly.n);
        return;
    }
    if (brute_empty) {
        ++t.empty;
        return;
    }
    assert_int_equal(fsa_x3_lp_setup(&p, &o, &g_lp), FSA_OK);
    g_lp.c[0] = 1.0;
    fsa_lp_result lr = FSA_LP_ITER_LIMIT;
    assert_int_equal(fsa_lp_solve(&g_lp, &lr), FSA_OK);
    assert_int_equal(lr, FSA_LP_OPTIMAL);
    for (int d = 0; d < DIRS; ++d) {
        const double th = 2.0 * kPi * d / DIRS, du = std::cos(th), dx = std::sin(th);
        double c[FSA_LP_MAX_VARS] = {0};
        c[0] = du;
        c[1] = dx;
        lr = FSA_LP_ITER_LIMIT;
        assert_int_equal(fsa_lp_reoptimize(&g_lp, c, &lr), FSA_OK);
        assert_int_equal(lr, FSA_LP_OPTIMAL);
        const double hb = br.support(du, dx);
        t.max_dev_poly = std::max(t.max_dev_poly, std::fabs(poly_support(res.poly, du, dx) - hb));
        t.max_dev_lp = std::max(t.max_dev_lp, std::fabs(g_lp.obj - hb));
    }
    ++t.compared;
    t.verts += res.poly.n;
}

void run_family(const char *name, uint64_t seed, int count, int nc, int sides, bool harsh)
{
    Mix r(seed);
    Tally t;
    count /= SHARE;
    for (int i = 0; i < count; ++i) {
        fsa_x3_problem p = random_problem(r, nc, harsh);
        fsa_x3_options o = fsa_x3_options_default();
        o.sides = sides;
        o.pyramid = r.coin(0.5) ? FSA_X3_INSCRIBED : FSA_X3_CIRCUMSCRIBED;
        o.gyroscopic = r.coin(0.5) ? 1 : 0;
        check_problem(p, o, t);
    }
    print_message("BRUTE | %-28s | %d problems: %d empty (both), %d compared in %d directions "
                  "(%.1f vertices each) | empty mismatches %d | max |support dev| polygon %.2e, "
                  "direct LP %.2e | %ld linear systems, %.1f LPs per problem\n",
                  name, t.problems, t.empty, t.compared, DIRS,
                  t.compared > 0 ? (double)t.verts / t.compared : 0.0, t.mismatched_empty,
                  t.max_dev_poly, t.max_dev_lp, t.systems, (double)t.lps / t.problems);
    assert_int_equal(t.mismatched_empty, 0);
    assert_true(t.max_dev_poly <= SUPPORT_TOL);
    assert_true(t.max_dev_lp <= SUPPORT_TOL);
    assert_true(t.compared >= count / 4); // the families are not mostly empty
}

void brute_three_contacts_4(void **)
{
    run_family("3 contacts, 4 sides", 0x3e4a11ULL, 2000, 3, 4, false);
    run_family("3 contacts, 4 sides, harsh", 0x3e4d44ULL, 1000, 3, 4, true);
}
void brute_three_contacts_8(void **) { run_family("3 contacts, 8 sides", 0x3e8b22ULL, 150, 3, 8, true); }
void brute_four_contacts_4(void **) { run_family("4 contacts, 4 sides", 0x4e4c33ULL, 60, 4, 4, false); }

/* inscribed-4 <= inscribed-8 <= circumscribed-8 <= circumscribed-4 on
 * random problems (no brute force needed: the core against itself): the
 * polygons nest (support values in DIRS directions), and DSM and SSM
 * follow. */
void ordering_random(void **)
{
    static const fsa_x3_pyramid pyr[4] = {FSA_X3_INSCRIBED, FSA_X3_INSCRIBED,
                                          FSA_X3_CIRCUMSCRIBED, FSA_X3_CIRCUMSCRIBED};
    static const int sides[4] = {4, 8, 8, 4};
    Mix r(0x0bde5ULL);
    const int count = 2000 / SHARE;
    int nonempty = 0, strict = 0, partial = 0;
    double max_gap = 0.0;
    double worst = -INFINITY; // largest support(inner) - support(outer)
    for (int i = 0; i < count; ++i) {
        const fsa_x3_problem p = random_problem(r, r.coin(0.5) ? 3 : 4, r.coin(0.5));
        fsa_x3_result res[4];
        for (int k = 0; k < 4; ++k) {
            fsa_x3_options o = fsa_x3_options_default();
            o.pyramid = pyr[k];
            o.sides = sides[k];
            assert_int_equal(fsa_x3_eval(&p, &o, &g_work, &res[k]), FSA_OK);
            if (!res[k].converged) { // FSA_X3_MAX_VERTS reached: inner, within gap
                ++partial;
                max_gap = std::max(max_gap, res[k].gap);
            }
        }
        for (int k = 0; k + 1 < 4; ++k) {
            if (res[k].poly.n == 0)
                continue;
            assert_true(res[k + 1].poly.n > 0);
            if (!res[k + 1].converged) // an unconverged inner FSA_k only helps
                continue;
            for (int d = 0; d < DIRS; ++d) {
                const double th = 2.0 * kPi * d / DIRS;
                worst = std::max(worst, poly_support(res[k].poly, std::cos(th), std::sin(th)) -
                                            poly_support(res[k + 1].poly, std::cos(th), std::sin(th)));
            }
            assert_true(res[k].m.dsm_mps <= res[k + 1].m.dsm_mps + SUPPORT_TOL);
            assert_true(res[k].m.ssm_mps2 <= res[k + 1].m.ssm_mps2 + SUPPORT_TOL);
        }
        nonempty += res[0].poly.n > 0;
        strict += res[0].poly.n > 0 && res[0].m.dsm_mps < res[3].m.dsm_mps - 1e-3;
    }
    print_message("ORDER | %d random problems (%d with inscribed-4 non-empty, %d with a DSM gap "
                  "> 1e-3 between inscribed-4 and circumscribed-4) | largest support excess of "
                  "an inner pyramid's FSA over the next: %.2e | %d FSAs of more than %d "
                  "vertices (inner, gap <= %.2e; not compared as the outer of a pair)\n",
                  count, nonempty, strict, worst, partial, FSA_X3_MAX_VERTS, max_gap);
    assert_true(worst <= SUPPORT_TOL);
    assert_true(partial <= count * 4 / 100);
    assert_true(max_gap < 0.05);
}

} // namespace

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(brute_three_contacts_4),
        cmocka_unit_test(brute_three_contacts_8),
        cmocka_unit_test(brute_four_contacts_4),
        cmocka_unit_test(ordering_random),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
