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
 */
/* The C++ headers come before cmocka.h, whose fail() macro would clash
 * with std::basic_ios::fail(). */
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "bumpsim.h"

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

}  // namespace

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(flat_ground_keeps_static_loads),
        cmocka_unit_test(default_bump_liftoff_matches_v_const),
        cmocka_unit_test(smooth_bump_liftoff_matches_v_const),
        cmocka_unit_test(speeds_around_liftoff),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
