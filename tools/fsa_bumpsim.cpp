// fsa-bumpsim: rigid-body (ODE) validation of the FSA's constant-speed
// limit over a road bump (the paper's Fig. 16 experiment, without
// suspension), and of the exact 3-D model's tip and slide limits on a
// level circle and a side slope. See bumpsim.h for the model and --help
// for the usage. The simulation does not use the fsa core; the model
// predictions printed next to it (--scene circle|slope) come from it
// (scene_models.h).
#include "bumpsim.h"
#include "scene_models.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace {

const char kProg[] = "fsa-bumpsim";

const char kUsage[] =
    "Usage: fsa-bumpsim MODE [options]\n"
    "       fsa-bumpsim --scene circle|slope [--limit | --sweep A0:A1:DA] [options]\n"
    "\n"
    "A rigid tricycle (no suspension, zero-radius wheels: the FSA's contact\n"
    "model) driven at constant speed over the cosine bump of\n"
    "'fsa-scene road-bump', z = H/2 (1 + cos(2 pi x/W)) for |x| < W/2, simulated\n"
    "with ODE (dWorldStep, stiff unilateral point contacts on the analytic\n"
    "surface). The speed held is the CG's 3-D speed (the FSA's sd); the\n"
    "tractive force acts at the three contacts, shared by normal load.\n"
    "\n"
    "Modes (exactly one):\n"
    "  --sweep V0:V1:DV  one pass at each speed V0, V0+DV, ... <= V1 (m/s);\n"
    "                    CSV header\n"
    "                    v,n_front,n_rear_left,n_rear_right,x_front,x_rear_left,\n"
    "                    x_rear_right,lift_front,lift_rear,speed_dev,accel_dev,\n"
    "                    friction_use\n"
    "                    n_*: minimum normal force over the pass / its static\n"
    "                    value on level ground (0 = the wheel left the ground);\n"
    "                    x_*: the wheel's contact x (m) there; lift_*: 1 if it\n"
    "                    reached 0; speed_dev: max |speed - v|/v, accel_dev: max\n"
    "                    |d speed/dt| (1 ms mean, m/s^2), friction_use: max\n"
    "                    |traction|/(sum of normal forces) (must stay below\n"
    "                    mu_x), all three before the first lift-off\n"
    "  --liftoff         lowest speeds at which the front wheel and the rear\n"
    "                    axle leave the ground, by bisection in --range; CSV\n"
    "                    header height,width,liftoff_front,liftoff_rear (m, m/s);\n"
    "                    a value equal to the range's top means 'not in range'\n"
    "  --trace V         time series of one pass at V m/s; CSV header\n"
    "                    t,x_cg,z_cg,pitch,speed,n_front,n_rear_left,n_rear_right,\n"
    "                    traction (s, m, m, rad ZYX, m/s, normalised, N)\n"
    "\n"
    "Options:\n"
    "  --vehicle FILE    vehicle INI, section [vehicle] (keys of\n"
    "                    data/vehicle.ini); default: the docs/model.md §Vehicle default\n"
    "  --height H        bump height, m (default 0.1)\n"
    "  --width W         bump length along the path, m (default 0.5)\n"
    "  --dt S            time step, s (default 1e-4)\n"
    "  --range LO:HI     --liftoff search range, m/s (default 0.2:8)\n"
    "  --erp E           contact gap correction per step, 0..1 (default 0.2)\n"
    "  --cfm C           ODE constraint force mixing (default 1e-9: rigid)\n"
    "  --tau S           speed loop time constant, s (default 2e-3)\n"
    "  --drive contacts|cg     where the speed-holding force acts (default\n"
    "                    contacts; cg: at the CG along the velocity)\n"
    "  --hold path|horizontal  which speed is held (default path: the CG's\n"
    "                    3-D speed; horizontal: its x velocity)\n"
    "  --out FILE        output file (default: standard output)\n"
    "  --help            this text\n"
    "\n"
    "Tip and slide scenes (--scene; default bump, the modes above):\n"
    "  circle            level circle of CG radius --radius, turning left at\n"
    "                    constant CG speed (a kinematic tricycle: front wheel\n"
    "                    steered, rear wheels fixed, so the CG slips sideways by\n"
    "                    asin(b/radius)); the value searched is the speed (m/s)\n"
    "  slope             straight along the contour of a side slope of --slope\n"
    "                    degrees (rising to the left), from --speed, at constant\n"
    "                    path acceleration: braking, and accelerating; the value\n"
    "                    is the deceleration or acceleration (m/s^2)\n"
    "  Friction is a box per wheel, |F_lat| <= mu_y N (ODE row) and the\n"
    "  traction or braking share |F_long| <= mu_x N: the circumscribed\n"
    "  4-pyramid of the models. A wheel lifts when its normal force falls to\n"
    "  --lift-tol of its static value on level ground; the vehicle slides when\n"
    "  a loaded wheel moves sideways faster than --slip-tol or a share exceeds\n"
    "  mu_x N.\n"
    "  --limit           (default) the lowest value in --range that tips or\n"
    "                    slides, by bisection, next to the quasi-3D\n"
    "                    (fsa_eval_point) and exact 3-D (fsa_x3_eval,\n"
    "                    circumscribed 4-pyramid) predictions; CSV header\n"
    "                    scene,quantity,unit,sim,event,wheel,quasi3d,exact3d,\n"
    "                    exact3d_sim_pose,quasi3d_optimism_pct,sim_vs_exact3d_pct\n"
    "                    (exact3d_sim_pose: the exact model at the simulation's\n"
    "                    heading; optimism: quasi3d / sim - 1; the slope's ssm\n"
    "                    row: the smaller of its braking and accelerating rows)\n"
    "  --sweep A0:A1:DA  one run per value (circle: speed; slope: braking\n"
    "                    deceleration); CSV header value,n_front,n_rear_left,\n"
    "                    n_rear_right,lift_front,lift_rear_left,lift_rear_right,\n"
    "                    slip_max,slid_lateral,slid_long,friction_use\n"
    "                    (n_*: min normal force / static; slip_max m/s)\n"
    "  --radius R        circle CG radius, m (default 8)\n"
    "  --slope DEG       side slope, degrees (default 20)\n"
    "  --speed V         slope: initial speed, m/s (default 3)\n"
    "  --range LO:HI     search range (default circle 1:12 m/s, slope 0.1:12 m/s^2)\n"
    "  --lift-tol Q      lift: normal force <= Q x static (default 1e-3 for the\n"
    "                    bump; 1e-5 for circle and slope, whose loads change\n"
    "                    slowly: its bias on the limit is about Q / (static\n"
    "                    load fraction left), 0.4 % at 1e-3 on the slope)\n"
    "  --slip-tol S      slide: lateral contact speed > S m/s (default 1e-3)\n"
    "\n"
    "Exit status: 0 success, 2 usage or input error, 1 output error or an FSA\n"
    "model that failed to evaluate (--scene circle|slope --limit).\n";

int usage(const std::string &msg)
{
    std::fprintf(stderr, "%s: %s\nTry '%s --help'.\n", kProg, msg.c_str(), kProg);
    return 2;
}

bool number(const char *s, double *out)
{
    char *end = nullptr;
    errno = 0;
    const double v = std::strtod(s, &end);
    if (end == s || *end != '\0' || errno != 0 || !std::isfinite(v)) {
        return false;
    }
    *out = v;
    return true;
}

// "A:B" or "A:B:C" into vals (n = 2 or 3).
bool numbers(const char *s, int n, double *vals)
{
    std::string str(s);
    int k = 0;
    size_t start = 0;
    while (k < n) {
        const size_t colon = str.find(':', start);
        const std::string part =
            str.substr(start, colon == std::string::npos ? std::string::npos : colon - start);
        if (!number(part.c_str(), &vals[k])) {
            return false;
        }
        ++k;
        if (colon == std::string::npos) {
            break;
        }
        start = colon + 1;
    }
    return k == n && str.find(':', start) == std::string::npos;
}

void put(FILE *f, double v) { std::fprintf(f, "%.6g", v + 0.0); }

// Values of a --sweep V0:V1:DV: V0 + k DV <= V1 (with a hair of slack).
int sweep_count(const double sweep[3])
{
    return (int)std::floor((sweep[1] - sweep[0]) / sweep[2] + 1e-9) + 1;
}

// ---- Tip and slide scenes (--scene circle|slope) ----------------------

enum class Scene { Bump, Circle, Slope };

struct SceneArgs {
    Scene scene = Scene::Bump;
    double radius_m = 8.0;
    double slope_deg = 20.0;
    double speed_mps = 3.0;  // slope: initial speed
};

constexpr double kPi = 3.14159265358979323846;

const char *wheel_name(int w)
{
    static const char *const kNames[] = {"front", "rear_left", "rear_right", "all"};
    return w >= 0 && w <= bumpsim::WHEELS ? kNames[w] : "none";
}

// One --limit row: the measured limit, the models, and how they compare.
void put_limit(FILE *f, const char *scene, const char *quantity, const char *unit,
               const bumpsim::Limit &lim, const scene_models::Prediction &p)
{
    std::fprintf(f, "%s,%s,%s,", scene, quantity, unit);
    put(f, lim.value);
    std::fprintf(f, ",%s,%s", lim.event(), wheel_name(lim.wheel()));
    for (double x : {p.quasi3d, p.exact3d, p.exact3d_sim}) {
        std::fputc(',', f);
        put(f, x);
    }
    std::fprintf(f, ",%.2f,%.2f\n", 100.0 * (p.quasi3d / lim.value - 1.0) + 0.0,
                 100.0 * (lim.value / p.exact3d - 1.0) + 0.0);
}

int scene_limit(FILE *f, const bumpsim::Vehicle &veh, const bumpsim::Options &opt,
                const SceneArgs &sa, const double range[2])
{
    const fsa_vehicle cv = scene_models::core_vehicle(veh);
    std::fputs("scene,quantity,unit,sim,event,wheel,quasi3d,exact3d,exact3d_sim_pose,"
               "quasi3d_optimism_pct,sim_vs_exact3d_pct\n",
               f);
    if (sa.scene == Scene::Circle) {
        const double b = veh.wheelbase - veh.cg_behind_front;
        const scene_models::Prediction p =
            scene_models::circle_v_const(cv, sa.radius_m, std::asin(b / sa.radius_m));
        if (!p.ok) {
            std::fprintf(stderr, "%s: the FSA models failed on this circle\n", kProg);
            return 1;
        }
        put_limit(f, "circle", "v_const", "m/s",
                  bumpsim::circle_limit(veh, sa.radius_m, opt, range[0], range[1]), p);
        return 0;
    }
    const double slope = sa.slope_deg * kPi / 180.0;
    const scene_models::SlopePrediction p = scene_models::slope_limits(cv, slope, sa.speed_mps);
    if (!p.ssm.ok) {
        std::fprintf(stderr, "%s: the FSA models failed on this slope\n", kProg);
        return 1;
    }
    const bumpsim::Limit brake =
        bumpsim::slope_limit(veh, slope, sa.speed_mps, true, opt, range[0], range[1]);
    const bumpsim::Limit accel =
        bumpsim::slope_limit(veh, slope, sa.speed_mps, false, opt, range[0], range[1]);
    put_limit(f, "slope", "braking", "m/s^2", brake, p.braking);
    put_limit(f, "slope", "accelerating", "m/s^2", accel, p.accelerating);
    put_limit(f, "slope", "ssm", "m/s^2", brake.value <= accel.value ? brake : accel, p.ssm);
    return 0;
}

void scene_sweep(FILE *f, const bumpsim::Vehicle &veh, const bumpsim::Options &opt,
                 const SceneArgs &sa, const double sweep[3])
{
    std::fputs("value,n_front,n_rear_left,n_rear_right,lift_front,lift_rear_left,"
               "lift_rear_right,slip_max,slid_lateral,slid_long,friction_use\n",
               f);
    const int n = sweep_count(sweep);
    for (int k = 0; k < n; ++k) {
        const double x = sweep[0] + k * sweep[2];
        const bumpsim::Outcome o =
            sa.scene == Scene::Circle
                ? bumpsim::circle_run(veh, sa.radius_m, x, opt)
                : bumpsim::slope_run(veh, sa.slope_deg * kPi / 180.0, sa.speed_mps, -x, opt);
        put(f, x);
        for (double q : o.n_min) {
            std::fputc(',', f);
            put(f, std::fmax(q, 0.0));
        }
        std::fprintf(f, ",%d,%d,%d,", o.lifted[0] ? 1 : 0, o.lifted[1] ? 1 : 0,
                     o.lifted[2] ? 1 : 0);
        put(f, std::fmax(o.slip_max[0], std::fmax(o.slip_max[1], o.slip_max[2])));
        std::fprintf(f, ",%d,%d,", o.slid_lateral ? 1 : 0, o.slid_long ? 1 : 0);
        put(f, o.friction_use);
        std::fputc('\n', f);
    }
}

}  // namespace

int main(int argc, char **argv)
{
    using namespace bumpsim;
    Vehicle veh;
    Bump bump;
    Options opt;
    const char *out_path = nullptr;
    enum { NONE, SWEEP, LIFTOFF, TRACE, LIMIT } mode = NONE;
    double sweep[3] = {0, 0, 0}, range[2] = {0.2, 8.0}, trace_v = 0.0;
    SceneArgs sa;
    bool range_given = false, lift_tol_given = false;

    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--help" || a == "-h") {
            std::fputs(kUsage, stdout);
            return 0;
        }
        if (a == "--liftoff" || a == "--limit") {
            if (mode != NONE) {
                return usage("give exactly one of --sweep, --liftoff, --trace, --limit");
            }
            mode = a == "--limit" ? LIMIT : LIFTOFF;
            continue;
        }
        static const char *const kValued[] = {
            "--sweep", "--trace",  "--range", "--vehicle", "--height", "--width",
            "--dt",    "--erp",    "--cfm",   "--tau",     "--drive",  "--hold",
            "--out",   "--scene",  "--radius", "--slope",  "--speed",  "--lift-tol",
            "--slip-tol"};
        bool known = false;
        for (const char *k : kValued) {
            known = known || a == k;
        }
        if (!known) {
            return usage("unknown argument '" + a + "'");
        }
        if (i + 1 >= argc) {
            return usage(a + " needs a value");
        }
        const char *val = argv[++i];
        double x = 0.0;
        if (a == "--sweep" || a == "--trace") {
            if (mode != NONE) {
                return usage("give exactly one of --sweep, --liftoff, --trace, --limit");
            }
            if (a == "--sweep") {
                mode = SWEEP;
                if (!numbers(val, 3, sweep) || !(sweep[0] > 0 && sweep[1] >= sweep[0] &&
                                                 sweep[2] > 0)) {
                    return usage(std::string("--sweep: '") + val + "' is not V0:V1:DV, 0 < V0 <= V1, DV > 0");
                }
            } else {
                mode = TRACE;
                if (!number(val, &trace_v) || !(trace_v > 0)) {
                    return usage(std::string("--trace: '") + val + "' is not a positive speed");
                }
            }
        } else if (a == "--range") {
            if (!numbers(val, 2, range) || !(range[0] > 0 && range[1] > range[0])) {
                return usage(std::string("--range: '") + val + "' is not LO:HI, 0 < LO < HI");
            }
            range_given = true;
        } else if (a == "--vehicle") {
            std::string err;
            if (!read_vehicle(val, &veh, &err)) {
                std::fprintf(stderr, "%s: %s\n", kProg, err.c_str());
                return 2;
            }
        } else if (a == "--height" || a == "--width" || a == "--dt" || a == "--erp" ||
                   a == "--cfm" || a == "--tau") {
            if (!number(val, &x) || !(x > 0) || (a == "--erp" && x > 1.0)) {
                return usage(a + ": '" + val + "' is not a positive number" +
                             (a == "--erp" ? " <= 1" : ""));
            }
            (a == "--height"  ? bump.height
             : a == "--width" ? bump.width
             : a == "--dt"    ? opt.dt
             : a == "--erp"   ? opt.erp
             : a == "--cfm"   ? opt.cfm
                              : opt.tau) = x;
        } else if (a == "--radius" || a == "--speed" || a == "--lift-tol" ||
                   a == "--slip-tol") {
            if (!number(val, &x) || !(x > 0)) {
                return usage(a + ": '" + val + "' is not a positive number");
            }
            (a == "--radius"   ? sa.radius_m
             : a == "--speed"  ? sa.speed_mps
             : a == "--lift-tol" ? opt.lift_tol
                               : opt.slip_tol) = x;
            lift_tol_given = lift_tol_given || a == "--lift-tol";
        } else if (a == "--slope") {
            if (!number(val, &sa.slope_deg) || !(sa.slope_deg >= 0 && sa.slope_deg < 90)) {
                return usage(std::string("--slope: '") + val + "' is not in [0, 90) degrees");
            }
        } else if (a == "--scene") {
            const std::string v = val;
            if (v != "bump" && v != "circle" && v != "slope") {
                return usage("--scene: bump, circle or slope");
            }
            sa.scene = v == "circle" ? Scene::Circle : v == "slope" ? Scene::Slope : Scene::Bump;
        } else if (a == "--drive") {
            const std::string v = val;
            if (v != "contacts" && v != "cg") {
                return usage("--drive: contacts or cg");
            }
            opt.drive = v == "cg" ? Drive::Cg : Drive::Contacts;
        } else if (a == "--hold") {
            const std::string v = val;
            if (v != "path" && v != "horizontal") {
                return usage("--hold: path or horizontal");
            }
            opt.hold = v == "horizontal" ? Hold::Horizontal : Hold::Path;
        } else if (a == "--out") {
            out_path = val;
        } else {
            return usage("unknown argument '" + a + "'");
        }
    }
    if (sa.scene != Scene::Bump) {
        if (mode != NONE && mode != LIMIT && mode != SWEEP) {
            return usage("--scene circle|slope takes --limit or --sweep");
        }
        mode = mode == NONE ? LIMIT : mode;
        if (!range_given) {
            range[0] = sa.scene == Scene::Circle ? 1.0 : 0.1;
            range[1] = 12.0;
        }
        if (!lift_tol_given) {
            opt.lift_tol = 1e-5;  // quasi-static loads: see --help
        }
        if (sa.scene == Scene::Circle &&
            !(sa.radius_m > veh.wheelbase - veh.cg_behind_front + veh.track)) {
            return usage("--radius: the circle must be larger than b + T");
        }
    } else if (mode == LIMIT) {
        return usage("--limit needs --scene circle|slope");
    }
    if (mode == NONE) {
        return usage("give one of --sweep, --liftoff, --trace");
    }
    FILE *f = out_path == nullptr ? stdout : std::fopen(out_path, "w");
    if (f == nullptr) {
        std::fprintf(stderr, "%s: %s: cannot open for writing: %s\n", kProg, out_path,
                     std::strerror(errno));
        return 2;
    }

    int rc = 0;
    if (sa.scene != Scene::Bump) {
        if (mode == LIMIT) {
            rc = scene_limit(f, veh, opt, sa, range);
        } else {
            scene_sweep(f, veh, opt, sa, sweep);
        }
    } else if (mode == SWEEP) {
        std::fputs("v,n_front,n_rear_left,n_rear_right,x_front,x_rear_left,x_rear_right,"
                   "lift_front,lift_rear,speed_dev,accel_dev,friction_use\n",
                   f);
        const int n = sweep_count(sweep);
        for (int k = 0; k < n; ++k) {
            const double v = sweep[0] + k * sweep[2];
            const Result r = run(veh, bump, v, opt, false);
            put(f, v);
            for (int i = 0; i < WHEELS; ++i) {
                std::fputc(',', f);
                put(f, std::fmax(r.n_min[i], 0.0));
            }
            for (int i = 0; i < WHEELS; ++i) {
                std::fputc(',', f);
                put(f, r.x_at_min[i]);
            }
            std::fprintf(f, ",%d,%d,", r.lifted[FRONT] ? 1 : 0,
                         r.lifted[REAR_LEFT] || r.lifted[REAR_RIGHT] ? 1 : 0);
            put(f, r.speed_dev);
            std::fputc(',', f);
            put(f, r.accel_dev);
            std::fputc(',', f);
            put(f, r.friction_use);
            std::fputc('\n', f);
        }
    } else if (mode == LIFTOFF) {
        const double vf = liftoff_speed(veh, bump, FRONT, opt, range[0], range[1]);
        const double vr = liftoff_speed(veh, bump, REAR_LEFT, opt, range[0], range[1]);
        std::fputs("height,width,liftoff_front,liftoff_rear\n", f);
        std::fprintf(f, "%.6g,%.6g,%.6g,%.6g\n", bump.height, bump.width, vf, vr);
    } else {
        std::vector<std::vector<double>> tr;
        (void)run(veh, bump, trace_v, opt, false, &tr, 10);
        std::fputs("t,x_cg,z_cg,pitch,speed,n_front,n_rear_left,n_rear_right,traction\n", f);
        for (const auto &row : tr) {
            for (size_t k = 0; k < row.size(); ++k) {
                if (k > 0) {
                    std::fputc(',', f);
                }
                std::fprintf(f, "%.9g", row[k] + 0.0);
            }
            std::fputc('\n', f);
        }
    }
    const bool bad = std::fflush(f) != 0 || std::ferror(f) != 0;
    if ((f != stdout && std::fclose(f) != 0) || bad) {
        std::fprintf(stderr, "%s: write error\n", kProg);
        return 1;
    }
    return rc;
}
