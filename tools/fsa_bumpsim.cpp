// fsa-bumpsim: rigid-body (ODE) validation of the FSA's constant-speed
// limit over a road bump (the paper's Fig. 16 experiment, without
// suspension). See bumpsim.h for the model and --help for the usage.
// Does not use the fsa core.
#include "bumpsim.h"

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
    "                    data/vehicle.ini); default: the MODEL.md vehicle\n"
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
    "Exit status: 0 success, 2 usage or input error, 1 output error.\n";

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

}  // namespace

int main(int argc, char **argv)
{
    using namespace bumpsim;
    Vehicle veh;
    Bump bump;
    Options opt;
    const char *out_path = nullptr;
    enum { NONE, SWEEP, LIFTOFF, TRACE } mode = NONE;
    double sweep[3] = {0, 0, 0}, range[2] = {0.2, 8.0}, trace_v = 0.0;

    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--help" || a == "-h") {
            std::fputs(kUsage, stdout);
            return 0;
        }
        if (a == "--liftoff") {
            if (mode != NONE) {
                return usage("give exactly one of --sweep, --liftoff, --trace");
            }
            mode = LIFTOFF;
            continue;
        }
        static const char *const kValued[] = {"--sweep", "--trace", "--range", "--vehicle",
                                              "--height", "--width", "--dt", "--erp", "--cfm",
                                              "--tau", "--drive", "--hold", "--out"};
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
                return usage("give exactly one of --sweep, --liftoff, --trace");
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
    if (mode == NONE) {
        return usage("give one of --sweep, --liftoff, --trace");
    }
    FILE *f = out_path == nullptr ? stdout : std::fopen(out_path, "w");
    if (f == nullptr) {
        std::fprintf(stderr, "%s: %s: cannot open for writing: %s\n", kProg, out_path,
                     std::strerror(errno));
        return 2;
    }

    if (mode == SWEEP) {
        std::fputs("v,n_front,n_rear_left,n_rear_right,x_front,x_rear_left,x_rear_right,"
                   "lift_front,lift_rear,speed_dev,accel_dev,friction_use\n",
                   f);
        const int n = (int)std::floor((sweep[1] - sweep[0]) / sweep[2] + 1e-9) + 1;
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
    return 0;
}
