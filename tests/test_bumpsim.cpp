/*
 * Rigid-body validation of the FSA's constant-speed limit (the paper's
 * Fig. 16 experiment without suspension; docs/results.md).
 *
 * The simulator (tools/bumpsim.cpp, ODE, independent of the fsa core)
 * drives the default rigid tricycle over a cosine road bump at constant
 * CG speed and finds the lowest speed at which the front wheel's normal
 * force reaches zero. The FSA side is the end-to-end tool chain run as
 * subprocesses from $FSA_BUILD: fsa-scene road-bump, then
 * fsa-analyze --v-const --step 0.01; its prediction is the minimum along
 * the path of v_const (the highest sd on the slice sdd = 0).
 *
 * Tests:
 *  - flat_ground_keeps_static_loads: with no bump every wheel keeps its
 *    static load (1e-3) at 3 m/s, and the speed holds.
 *  - default_bump_liftoff_matches_v_const: 0.1 m x 0.5 m bump, lift-off
 *    speed within 10 % of the FSA's v_const (the criterion; it
 *    agrees to well under 1 % today), and below the DSM, which lies higher
 *    (braking moves load onto the front wheel).
 *  - smooth_bump_liftoff_matches_v_const: the same for 0.1 m x 1.5 m.
 *  - speeds_around_liftoff: at 0.9 x the lift-off speed no wheel leaves the
 *    ground, at 1.1 x the front wheel does; before lift-off the held speed
 *    is within 0.5 % and the traction needs less friction than mu_x.
 *
 * Exact 3-D vs quasi-3D (docs/results.md "Exact 3-D vs quasi-3D: ODE
 * validation"): the simulator's tip and slide scenes against closed forms
 * of the rigid tricycle's statics derived here (below, "Closed forms"),
 * and the core's predictions (tools/scene_models, linking libfsa) against
 * the same closed forms:
 *  - circle_tips_as_exact3d_predicts: level circle of CG radius 8 m, the
 *    inner rear wheel lifts within 0.5 % of the exact model at the sim's
 *    heading and within 5 % of it at the FSA's heading (tangent); the
 *    quasi-3D v_const is optimistic by more than 5 % (it is 20 %).
 *  - slope_braking_tips_as_exact3d_predicts: 20 deg side slope along the
 *    contour: braking tips (uphill rear wheel) within 0.5 % of the exact
 *    braking limit, quasi-3D optimistic by more than 5 % (120 %);
 *    accelerating slides at mu_x g0 cos(gamma), as both models say.
 *  - low_friction_circle_slides: mu_y = 0.4 on the 8 m circle: the rear
 *    axle slides (no wheel lifts) within 0.5 % of the kinematic
 *    tricycle's closed form; both models agree within 5 % (optimistic by
 *    about 1 %: they may balance the yaw moment with longitudinal
 *    friction, the sim's free-rolling wheels cannot).
 */
/* The C++ headers come before cmocka.h, whose fail() macro would clash
 * with std::basic_ios::fail(). */
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "bumpsim.h"
#include "scene_models.h"

#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

extern "C" {
#include <cmocka.h>
}

namespace {

std::string g_build;  // absolute $FSA_BUILD
std::string g_dir;    // scratch directory

struct Fsa {
    double v_const;  // min over the path of v_const, m/s
    double dsm;      // min over the path of the DSM, m/s
};

void fail_with(const std::string &msg)
{
    print_error("%s\n", msg.c_str());
    fail();
}

// Run fsa-scene road-bump and fsa-analyze --v-const; min v_const and DSM.
Fsa fsa_limits(double height, double width)
{
    const std::string asc = g_dir + "/bump.asc", path = g_dir + "/bump.csv",
                      out = g_dir + "/margins.csv";
    std::ostringstream cmd;
    cmd << "'" << g_build << "/fsa-scene' road-bump --height " << height << " --width " << width
        << " --asc '" << asc << "' --path '" << path << "' && '" << g_build
        << "/fsa-analyze' --terrain '" << asc << "' --path '" << path << "' --vehicle '"
        << g_dir << "/veh.ini' --step 0.01 --v-const --out '" << out << "'";
    if (std::system(cmd.str().c_str()) != 0) {
        fail_with("failed: " + cmd.str());
    }
    std::ifstream f(out);
    std::string line;
    std::getline(f, line);
    std::vector<std::string> head;
    {
        std::stringstream ss(line);
        std::string h;
        while (std::getline(ss, h, ',')) {
            head.push_back(h);
        }
    }
    int c_vc = -1, c_dsm = -1, c_st = -1;
    for (size_t k = 0; k < head.size(); ++k) {
        c_vc = head[k] == "v_const" ? (int)k : c_vc;
        c_dsm = head[k] == "dsm" ? (int)k : c_dsm;
        c_st = head[k] == "status" ? (int)k : c_st;
    }
    assert_true(c_vc >= 0 && c_dsm >= 0 && c_st >= 0);
    Fsa r = {INFINITY, INFINITY};
    int rows = 0;
    while (std::getline(f, line)) {
        std::vector<std::string> cell;
        std::stringstream ss(line);
        std::string c;
        while (std::getline(ss, c, ',')) {
            cell.push_back(c);
        }
        assert_int_equal(cell.size(), head.size());
        if (cell[c_st] != "ok") {
            fail_with("non-ok row on the road-bump scene: " + line);
        }
        r.v_const = fmin(r.v_const, atof(cell[c_vc].c_str()));
        r.dsm = fmin(r.dsm, atof(cell[c_dsm].c_str()));
        ++rows;
    }
    assert_true(rows > 100);
    return r;
}

void compare(double height, double width)
{
    bumpsim::Vehicle veh;
    std::string err;
    assert_true(bumpsim::read_vehicle((g_dir + "/veh.ini").c_str(), &veh, &err));
    const Fsa fsa = fsa_limits(height, width);
    bumpsim::Bump bump;
    bump.height = height;
    bump.width = width;
    const double lift =
        bumpsim::liftoff_speed(veh, bump, bumpsim::FRONT, bumpsim::Options(), 0.2, 8.0);
    print_message("bump %g x %g m: sim front lift-off %.4f m/s, FSA v_const %.4f m/s "
                  "(%+.2f %%), DSM %.4f m/s (%+.2f %%)\n",
                  height, width, lift, fsa.v_const, 100.0 * (lift / fsa.v_const - 1.0), fsa.dsm,
                  100.0 * (fsa.dsm / lift - 1.0));
    assert_true(lift < 8.0);  // it does lift off in the range
    if (!(fabs(lift - fsa.v_const) <= 0.10 * fsa.v_const)) {
        fail_with("lift-off and v_const disagree by more than 10 %");
    }
    assert_true(fsa.dsm > lift);
}

int setup(void **state)
{
    (void)state;
    const char *build = getenv("FSA_BUILD");
    char cwd[4096], tmpl[] = "/tmp/fsa_test_bumpsim_XXXXXX";
    if (build == nullptr || getcwd(cwd, sizeof cwd) == nullptr || mkdtemp(tmpl) == nullptr) {
        fprintf(stderr, "FSA_BUILD is not set (scripts/run-tests.sh sets it) or no scratch\n");
        return -1;
    }
    g_build = build[0] == '/' ? std::string(build) : std::string(cwd) + "/" + build;
    g_dir = tmpl;
    std::ofstream(g_dir + "/veh.ini")
        << "[vehicle]\nmass = 300\nwheelbase = 1.6\ntrack = 1.2\ncg_behind_front = 0.8\n"
           "cg_height = 0.6\nixx = 50\niyy = 80\nizz = 90\nmu_x = 0.8\nmu_y = 0.7\n"
           "v_max = 10\n";
    return 0;
}

int teardown(void **state)
{
    (void)state;
    for (const char *name : {"veh.ini", "bump.asc", "bump.csv", "margins.csv"}) {
        unlink((g_dir + "/" + name).c_str());
    }
    return rmdir(g_dir.c_str());
}

void flat_ground_keeps_static_loads(void **state)
{
    (void)state;
    bumpsim::Vehicle veh;
    bumpsim::Bump flat;
    flat.height = 0.0;
    const bumpsim::Result r = bumpsim::run(veh, flat, 3.0, bumpsim::Options(), false);
    for (int i = 0; i < bumpsim::WHEELS; ++i) {
        if (!(fabs(r.n_min[i] - 1.0) < 1e-3)) {
            print_error("wheel %d: n_min %.6f on level ground\n", i, r.n_min[i]);
            fail();
        }
        assert_false(r.lifted[i]);
    }
    assert_true(r.speed_dev < 1e-4);
}

void default_bump_liftoff_matches_v_const(void **state)
{
    (void)state;
    compare(0.1, 0.5);
}

void smooth_bump_liftoff_matches_v_const(void **state)
{
    (void)state;
    compare(0.1, 1.5);
}

void speeds_around_liftoff(void **state)
{
    (void)state;
    bumpsim::Vehicle veh;
    bumpsim::Bump bump;
    const bumpsim::Options opt;
    const double lift = bumpsim::liftoff_speed(veh, bump, bumpsim::FRONT, opt, 0.2, 8.0);
    const bumpsim::Result below = bumpsim::run(veh, bump, 0.9 * lift, opt, false);
    const bumpsim::Result above = bumpsim::run(veh, bump, 1.1 * lift, opt, false);
    for (int i = 0; i < bumpsim::WHEELS; ++i) {
        assert_false(below.lifted[i]);
        assert_true(below.n_min[i] > 0.0);
    }
    assert_true(below.n_min[bumpsim::FRONT] < 0.5);  // but it comes close
    assert_true(above.lifted[bumpsim::FRONT]);
    assert_true(below.speed_dev < 5e-3);
    assert_true(below.friction_use < veh.mu_x);
}

// ---- Exact 3-D vs quasi-3D -------------------------------------------

const double kG0 = 9.80665;
const double kPi = 3.14159265358979323846;
const double kRho = 8.0;                    // circle CG radius, m
const double kSlope = 20.0 * kPi / 180.0;   // side slope, rad
const double kV0 = 3.0;                     // slope: initial speed, m/s

/* Closed forms (statics of the rigid tricycle, ground-plane coordinates
 * about the CG, x forward, y left: F at (a, 0), RL (-b, T/2), RR
 * (-b, -T/2); the CG h above the ground). A wheel lifts when the line of
 * gravity plus the inertial force -m cdd through the CG meets the ground
 * outside the support triangle: at (X, Y) = h (-cdd_x, -cdd_y) / g_n.
 *
 * Level circle, left turn, CG speed v, q = v^2 / (rho g0):
 *  - the FSA's pose (heading = CG tangent): cdd = (0, q g0); the line
 *    crosses the edge F-RR, Y = -(T/2)(a - X)/L, when q h = a T / (2 L):
 *    v = sqrt(rho g0 a T / (2 h L)) (test_exact3d.c, 6.263 m/s);
 *  - the simulation's kinematic tricycle (rear wheels fixed): the centre
 *    of the turn lies on the rear axle line, R_r = sqrt(rho^2 - b^2) from
 *    its midpoint, so cdd = q g0 (-b, R_r) / rho and (X, Y) = q h (b,
 *    -R_r) / rho: on F-RR when q h (R_r + T b / (2 L)) / rho = a T / (2 L).
 *  - slide of that tricycle: the front force along its lateral axis
 *    (steered by beta, tan beta = L / R_r) and the rear axle's along body
 *    y balance the yaw moment, a F_f cos(beta) = b F_r, and the lateral
 *    force, F_f cos(beta) + F_r = m v^2 R_r / rho^2, so F_r = m v^2 R_r a /
 *    (L rho^2), F_f = F_r b / (a cos(beta)); the loads with the forward
 *    inertial component m v^2 b / rho^2 at height h: N_F = m (g0 b + v^2 b
 *    h / rho^2) / L, N_r = m (g0 a - v^2 b h / rho^2) / L. The axle slides
 *    first whose F reaches mu_y N.
 * Side slope gamma (ground rising to the left), braking at D: X = D h /
 * (g0 cos gamma), Y = -h tan gamma; on F-RR at D = g0 cos(gamma) (a - 2 L
 * h tan(gamma) / T) / h (test_exact3d.c, 3.34 m/s^2). Accelerating is
 * friction bound, mu_x g0 cos(gamma) (the traction shared by load).
 * Quasi-3D: v_const = sqrt(g0 rho min(mu_y, T / (2 h))) (docs/model.md §Closed forms, case 2,
 * roll and yaw planes), braking = SSM = mu_x g0 cos(gamma) (the pitch
 * plane's friction with mu_x < a/h). */
double tip_circle_fsa_pose(const bumpsim::Vehicle &v, double rho)
{
    return sqrt(rho * kG0 * v.cg_behind_front * v.track / (2.0 * v.cg_height * v.wheelbase));
}

double tip_circle_sim_pose(const bumpsim::Vehicle &v, double rho)
{
    const double L = v.wheelbase, a = v.cg_behind_front, b = L - a, T = v.track;
    const double r_rear = sqrt(rho * rho - b * b);
    const double q = a * T / (2.0 * L) * rho / (v.cg_height * (r_rear + T * b / (2.0 * L)));
    return sqrt(q * rho * kG0);
}

double slide_circle_sim(const bumpsim::Vehicle &v, double rho)
{
    const double L = v.wheelbase, a = v.cg_behind_front, b = L - a, h = v.cg_height;
    const double r_rear = sqrt(rho * rho - b * b), mu = v.mu_y;
    /* front: v^2 (R_r b / cos(beta) - mu b h) = mu g0 b rho^2, 1/cos(beta) = sqrt(R_r^2 + L^2) / R_r */
    const double front = mu * kG0 * rho * rho / (sqrt(r_rear * r_rear + L * L) - mu * h);
    /* rear: v^2 (R_r a + mu b h) = mu g0 a rho^2 */
    const double rear = mu * kG0 * a * rho * rho / (r_rear * a + mu * b * h);
    return sqrt(fmin(front, rear));
}

double brake_tip_slope(const bumpsim::Vehicle &v, double gamma)
{
    return kG0 * cos(gamma) *
           (v.cg_behind_front - 2.0 * v.wheelbase * v.cg_height * tan(gamma) / v.track) /
           v.cg_height;
}

double quasi_circle(const bumpsim::Vehicle &v, double rho)
{
    return sqrt(kG0 * rho * fmin(v.mu_y, v.track / (2.0 * v.cg_height)));
}

bumpsim::Options scene_options()
{
    bumpsim::Options o;
    o.lift_tol = 1e-5;  // fsa-bumpsim's default for these scenes
    return o;
}

// |got / want - 1| <= tol, else fail with the numbers.
void check_rel(const char *what, double got, double want, double tol)
{
    print_message("%-44s %.5f vs %.5f (%+.3f %%, tolerance %.1f %%)\n", what, got, want,
                  100.0 * (got / want - 1.0), 100.0 * tol);
    if (!(fabs(got / want - 1.0) <= tol)) {
        fail_with(std::string(what) + ": outside the tolerance");
    }
}

// The quasi-3D prediction is optimistic by more than the agreement
// tolerance (5 %): the physics claim of the exact model.
void check_optimistic(const char *what, double quasi, double sim)
{
    print_message("%-44s quasi-3D %.5f vs sim %.5f: optimistic by %.1f %%\n", what, quasi, sim,
                  100.0 * (quasi / sim - 1.0));
    if (!(quasi > 1.05 * sim)) {
        fail_with(std::string(what) + ": quasi-3D not optimistic by more than 5 %");
    }
}

void circle_tips_as_exact3d_predicts(void **state)
{
    (void)state;
    const bumpsim::Vehicle veh;
    const bumpsim::Options opt = scene_options();
    const double b = veh.wheelbase - veh.cg_behind_front;
    const double want_sim = tip_circle_sim_pose(veh, kRho), want = tip_circle_fsa_pose(veh, kRho);
    /* The core reproduces the closed forms (the predictions fsa-bumpsim prints). */
    const scene_models::Prediction p =
        scene_models::circle_v_const(scene_models::core_vehicle(veh), kRho, asin(b / kRho));
    assert_true(p.ok);
    assert_true(fabs(p.exact3d / want - 1.0) < 1e-6);
    assert_true(fabs(p.exact3d_sim / want_sim - 1.0) < 1e-6);
    assert_true(fabs(p.quasi3d / quasi_circle(veh, kRho) - 1.0) < 1e-6);

    const bumpsim::Limit lim = bumpsim::circle_limit(veh, kRho, opt, 1.0, 12.0);
    assert_string_equal(lim.event(), "tip");
    assert_int_equal(lim.wheel(), bumpsim::REAR_LEFT);  // the inner rear wheel
    check_rel("circle 8 m: tip vs exact 3-D at the sim's pose", lim.value, want_sim, 0.005);
    check_rel("circle 8 m: tip vs exact 3-D at the FSA's pose", lim.value, want, 0.05);
    check_optimistic("circle 8 m: v_const", p.quasi3d, lim.value);
    /* Around the limit: the bisection's premise, and no slide before it. */
    const bumpsim::Outcome below = bumpsim::circle_run(veh, kRho, 0.98 * lim.value, opt);
    const bumpsim::Outcome above = bumpsim::circle_run(veh, kRho, 1.02 * lim.value, opt);
    assert_false(below.failed());
    assert_true(below.speed_dev < 1e-3);
    assert_true(above.lifted[bumpsim::REAR_LEFT]);
}

void slope_braking_tips_as_exact3d_predicts(void **state)
{
    (void)state;
    const bumpsim::Vehicle veh;
    const bumpsim::Options opt = scene_options();
    const double want = brake_tip_slope(veh, kSlope);
    const double friction = veh.mu_x * kG0 * cos(kSlope);
    const scene_models::SlopePrediction p =
        scene_models::slope_limits(scene_models::core_vehicle(veh), kSlope, kV0);
    assert_true(p.ssm.ok);
    assert_true(fabs(p.braking.exact3d / want - 1.0) < 1e-6);
    assert_true(fabs(p.ssm.exact3d / want - 1.0) < 1e-6);
    assert_true(fabs(p.braking.quasi3d / friction - 1.0) < 1e-6);
    assert_true(fabs(p.ssm.quasi3d / friction - 1.0) < 1e-6);
    assert_true(fabs(p.accelerating.exact3d / friction - 1.0) < 1e-6);

    const bumpsim::Limit brake = bumpsim::slope_limit(veh, kSlope, kV0, true, opt, 0.1, 12.0);
    assert_string_equal(brake.event(), "tip");
    assert_int_equal(brake.wheel(), bumpsim::REAR_LEFT);  // the uphill rear wheel
    check_rel("slope 20 deg: braking tip vs exact 3-D", brake.value, want, 0.005);
    check_optimistic("slope 20 deg: braking limit (= SSM)", p.braking.quasi3d, brake.value);
    const bumpsim::Limit accel = bumpsim::slope_limit(veh, kSlope, kV0, false, opt, 0.1, 12.0);
    assert_string_equal(accel.event(), "slide");
    assert_true(accel.at.slid_long);
    check_rel("slope 20 deg: accelerating slide vs both", accel.value, friction, 0.005);
}

void low_friction_circle_slides(void **state)
{
    (void)state;
    bumpsim::Vehicle veh;
    veh.mu_y = 0.4;
    const bumpsim::Options opt = scene_options();
    const double b = veh.wheelbase - veh.cg_behind_front;
    const double want = slide_circle_sim(veh, kRho);
    assert_true(want < tip_circle_sim_pose(veh, kRho));  // it slides before it tips
    const scene_models::Prediction p =
        scene_models::circle_v_const(scene_models::core_vehicle(veh), kRho, asin(b / kRho));
    assert_true(p.ok);
    assert_true(fabs(p.quasi3d / quasi_circle(veh, kRho) - 1.0) < 1e-6);

    const bumpsim::Limit lim = bumpsim::circle_limit(veh, kRho, opt, 1.0, 12.0);
    assert_string_equal(lim.event(), "slide");
    assert_true(lim.at.slid_lateral);
    assert_true(lim.wheel() == bumpsim::REAR_LEFT || lim.wheel() == bumpsim::REAR_RIGHT);
    check_rel("circle 8 m, mu_y 0.4: slide vs closed form", lim.value, want, 0.005);
    check_rel("circle 8 m, mu_y 0.4: slide vs exact 3-D", lim.value, p.exact3d, 0.05);
    check_rel("circle 8 m, mu_y 0.4: slide vs quasi-3D", lim.value, p.quasi3d, 0.05);
}

}  // namespace

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(flat_ground_keeps_static_loads),
        cmocka_unit_test(default_bump_liftoff_matches_v_const),
        cmocka_unit_test(smooth_bump_liftoff_matches_v_const),
        cmocka_unit_test(speeds_around_liftoff),
        cmocka_unit_test(circle_tips_as_exact3d_predicts),
        cmocka_unit_test(slope_braking_tips_as_exact3d_predicts),
        cmocka_unit_test(low_friction_circle_slides),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
