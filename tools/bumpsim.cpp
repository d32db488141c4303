// Rigid-tricycle road-bump simulation with ODE: see bumpsim.h.
#include "bumpsim.h"

#include <ode/ode.h>
#include <ini.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace bumpsim {

namespace {

constexpr double kG0 = 9.80665;  // MODEL.md
constexpr double kPi = 3.14159265358979323846;
constexpr double kLeadIn = 0.3;   // front wheel starts this far before the bump, m
constexpr double kSettle = 0.1;   // ... and is recorded from this far before it, m
constexpr double kRunOut = 0.1;   // stop this far past the bump, m

// dInitODE2 once for the process; dCloseODE at exit.
struct OdeLibrary {
    OdeLibrary() { dInitODE2(0); }
    ~OdeLibrary() { dCloseODE(); }
};

void ensure_ode()
{
    static OdeLibrary lib;
    (void)lib;
}

struct Vec {
    double x, y, z;
};

Vec body_point(dBodyID b, const Vec &r)
{
    dVector3 p;
    dBodyGetRelPointPos(b, r.x, r.y, r.z, p);
    return {p[0], p[1], p[2]};
}

// Body-frame offsets of the wheels from the CG.
void wheel_offsets(const Vehicle &v, Vec r[WHEELS])
{
    const double a = v.cg_behind_front, b = v.wheelbase - v.cg_behind_front;
    r[FRONT] = {a, 0.0, -v.cg_height};
    r[REAR_LEFT] = {-b, 0.5 * v.track, -v.cg_height};
    r[REAR_RIGHT] = {-b, -0.5 * v.track, -v.cg_height};
}

// ZYX Euler pitch of the body (nose up negative, as fsa-analyze).
double body_pitch(dBodyID b)
{
    const dReal *R = dBodyGetRotation(b);  // row-major 3x4
    return std::atan2(-R[8], std::sqrt(R[0] * R[0] + R[4] * R[4]));
}

}  // namespace

double Bump::z(double x) const
{
    return std::fabs(x) < 0.5 * width ? 0.5 * height * (1.0 + std::cos(2.0 * kPi * x / width))
                                       : 0.0;
}

double Bump::dzdx(double x) const
{
    return std::fabs(x) < 0.5 * width
               ? -0.5 * height * (2.0 * kPi / width) * std::sin(2.0 * kPi * x / width)
               : 0.0;
}

double static_normal(const Vehicle &v, int wheel)
{
    const double w = v.mass * kG0, L = v.wheelbase, a = v.cg_behind_front;
    return wheel == FRONT ? w * (L - a) / L : 0.5 * w * a / L;
}

Result run(const Vehicle &veh, const Bump &bump, double v, const Options &opt, bool front_only,
           std::vector<std::vector<double>> *trace, int every)
{
    ensure_ode();
    Result res;
    res.v = v;
    for (int i = 0; i < WHEELS; ++i) {
        res.n_min[i] = INFINITY;
    }
    Vec r[WHEELS];
    wheel_offsets(veh, r);
    double n_static[WHEELS];
    for (int i = 0; i < WHEELS; ++i) {
        n_static[i] = static_normal(veh, i);
    }

    dWorldID world = dWorldCreate();
    dWorldSetGravity(world, 0.0, 0.0, -kG0);
    dWorldSetERP(world, opt.erp);
    dWorldSetCFM(world, opt.cfm);
    dWorldSetContactSurfaceLayer(world, 0.0);
    dWorldSetContactMaxCorrectingVel(world, dInfinity);
    dBodyID body = dBodyCreate(world);
    dMass mass;
    dMassSetParameters(&mass, veh.mass, 0, 0, 0, veh.ixx, veh.iyy, veh.izz, 0, 0, 0);
    dBodySetMass(body, &mass);
    dBodySetGyroscopicMode(body, 1);
    const double x0 = -0.5 * bump.width - kLeadIn - veh.cg_behind_front;
    dBodySetPosition(body, x0, 0.0, veh.cg_height);
    dBodySetLinearVel(body, v, 0.0, 0.0);
    dJointGroupID group = dJointGroupCreate(0);

    // Speed loop: PI on the tractive force, critically damped for an
    // effective mass m with time constant tau.
    const double kp = veh.mass / opt.tau, ki = veh.mass / (4.0 * opt.tau * opt.tau);
    double integ = 0.0, force = 0.0;
    double n_prev[WHEELS] = {n_static[0], n_static[1], n_static[2]};
    const double dist = bump.width + kLeadIn + kRunOut + (front_only ? 0.0 : veh.wheelbase);
    const long max_steps = (long)(10.0 * dist / (v * opt.dt)) + 10000;
    const int avg = 10;  // steps in the accel_dev mean
    std::vector<double> hist(avg + 1, v);
    bool any_lift = false;
    double t = 0.0;

    for (long k = 0; k < max_steps; ++k) {
        dJointFeedback fb[WHEELS];
        bool touching[WHEELS] = {false, false, false};
        Vec p[WHEELS], n[WHEELS], tan[WHEELS];
        for (int i = 0; i < WHEELS; ++i) {
            p[i] = body_point(body, r[i]);
            const double s = bump.dzdx(p[i].x), nz = 1.0 / std::sqrt(1.0 + s * s);
            n[i] = {-s * nz, 0.0, nz};
            tan[i] = {nz, 0.0, s * nz};
            // gap along the normal, first order (exact on the flat; the
            // curvature term is ~kappa*gap^2, below 1e-9 m here)
            const double depth = (bump.z(p[i].x) - p[i].z) * nz;
            if (depth <= -opt.gap) {
                continue;
            }
            dContact c;
            std::memset(&c, 0, sizeof c);
            c.surface.mode = dContactMu2 | dContactFDir1 | dContactApprox1 | dContactMotionN;
            c.surface.mu = 0.0;  // free rolling: no longitudinal friction row
            c.surface.mu2 = veh.mu_y;
            c.surface.motionN = opt.erp / opt.dt * depth;  // signed Baumgarte term
            c.geom.pos[0] = p[i].x + depth * n[i].x;
            c.geom.pos[1] = p[i].y;
            c.geom.pos[2] = p[i].z + depth * n[i].z;
            c.geom.normal[0] = n[i].x;
            c.geom.normal[1] = n[i].y;
            c.geom.normal[2] = n[i].z;
            c.geom.depth = 0.0;  // all of the correction is in motionN
            c.fdir1[0] = tan[i].x;
            c.fdir1[1] = tan[i].y;
            c.fdir1[2] = tan[i].z;
            dJointID j = dJointCreateContact(world, group, &c);
            dJointAttach(j, body, nullptr);
            dJointSetFeedback(j, &fb[i]);
            touching[i] = true;
        }
        // Traction.
        double n_sum = 0.0;
        for (int i = 0; i < WHEELS; ++i) {
            n_sum += touching[i] ? n_prev[i] : 0.0;
        }
        if (opt.drive == Drive::Contacts) {
            for (int i = 0; i < WHEELS && n_sum > 0.0; ++i) {
                if (touching[i] && n_prev[i] > 0.0) {
                    const double fi = force * n_prev[i] / n_sum;
                    dBodyAddForceAtPos(body, fi * tan[i].x, fi * tan[i].y, fi * tan[i].z, p[i].x,
                                       p[i].y, p[i].z);
                }
            }
        } else {
            const dReal *lv = dBodyGetLinearVel(body);
            const double sp = std::sqrt(lv[0] * lv[0] + lv[1] * lv[1] + lv[2] * lv[2]);
            if (sp > 0.0) {
                dBodyAddForce(body, force * lv[0] / sp, force * lv[1] / sp, force * lv[2] / sp);
            }
        }

        dWorldStep(world, opt.dt);
        t += opt.dt;
        res.steps = k + 1;

        double n_now[WHEELS];
        for (int i = 0; i < WHEELS; ++i) {
            n_now[i] = 0.0;
            if (touching[i]) {
                n_now[i] = fb[i].f1[0] * n[i].x + fb[i].f1[1] * n[i].y + fb[i].f1[2] * n[i].z;
            }
            n_prev[i] = n_now[i] > 0.0 ? n_now[i] : 0.0;
        }
        dJointGroupEmpty(group);

        const dReal *lv = dBodyGetLinearVel(body);
        const double speed = opt.hold == Hold::Path
                                 ? std::sqrt(lv[0] * lv[0] + lv[1] * lv[1] + lv[2] * lv[2])
                                 : lv[0];
        const double e = v - speed;
        integ += e * opt.dt;
        force = kp * e + ki * integ;
        hist.erase(hist.begin());
        hist.push_back(speed);

        const Vec pf = body_point(body, r[FRONT]), pr = body_point(body, r[REAR_LEFT]);
        const bool recording = pf.x >= -0.5 * bump.width - kSettle;
        if (recording) {
            for (int i = 0; i < WHEELS; ++i) {
                const double q = n_now[i] / n_static[i];
                if (q < res.n_min[i]) {
                    res.n_min[i] = q;
                    res.x_at_min[i] = p[i].x;
                }
                if (q <= opt.lift_tol) {
                    res.lifted[i] = true;
                    any_lift = true;
                }
            }
            if (!any_lift) {
                res.speed_dev = std::fmax(res.speed_dev, std::fabs(e) / v);
                res.accel_dev =
                    std::fmax(res.accel_dev, std::fabs(hist[avg] - hist[0]) / (avg * opt.dt));
                if (n_sum > 0.0) {
                    res.friction_use = std::fmax(res.friction_use, std::fabs(force) / n_sum);
                }
            }
        }
        if (trace != nullptr && k % every == 0) {
            const dReal *pos = dBodyGetPosition(body);
            trace->push_back({t, pos[0], pos[2], body_pitch(body), speed, n_now[0] / n_static[0],
                              n_now[1] / n_static[1], n_now[2] / n_static[2], force});
        }
        if (front_only ? (pf.x > 0.5 * bump.width + kRunOut || res.lifted[FRONT])
                       : pr.x > 0.5 * bump.width + kRunOut) {
            break;
        }
    }
    dJointGroupDestroy(group);
    dBodyDestroy(body);
    dWorldDestroy(world);
    return res;
}

double liftoff_speed(const Vehicle &veh, const Bump &bump, int wheel, const Options &opt,
                     double lo, double hi, double rel_tol)
{
    const bool front = wheel == FRONT;
    auto lifts = [&](double v) { return run(veh, bump, v, opt, front).lifted[wheel]; };
    if (lifts(lo)) {
        return lo;
    }
    if (!lifts(hi)) {
        return hi;
    }
    while (hi - lo > rel_tol * hi) {
        const double mid = 0.5 * (lo + hi);
        (lifts(mid) ? hi : lo) = mid;
    }
    return 0.5 * (lo + hi);
}

// ------------------------------------------------------------------
// Vehicle INI

namespace {

struct IniState {
    Vehicle v;
    unsigned seen = 0;
    std::string err;  // why the handler stopped (ini_parse returns the line)
};

struct Key {
    const char *name;
    double Vehicle::*field;
};

const Key kKeys[] = {
    {"mass", &Vehicle::mass},       {"wheelbase", &Vehicle::wheelbase},
    {"track", &Vehicle::track},     {"cg_behind_front", &Vehicle::cg_behind_front},
    {"cg_height", &Vehicle::cg_height}, {"ixx", &Vehicle::ixx},
    {"iyy", &Vehicle::iyy},         {"izz", &Vehicle::izz},
    {"mu_x", &Vehicle::mu_x},       {"mu_y", &Vehicle::mu_y},
    {"v_max", &Vehicle::v_max},
};
constexpr unsigned kNumKeys = sizeof kKeys / sizeof kKeys[0];

int on_entry(void *user, const char *section, const char *name, const char *value)
{
    IniState *st = static_cast<IniState *>(user);
    if (std::strcmp(section, "vehicle") != 0) {
        return 1;  // other sections are not ours
    }
    for (unsigned k = 0; k < kNumKeys; ++k) {
        if (std::strcmp(name, kKeys[k].name) == 0) {
            char *end = nullptr;
            const double x = std::strtod(value, &end);
            if (end == value || *end != '\0' || !std::isfinite(x)) {
                st->err = std::string("'") + value + "' is not a finite number";
                return 0;
            }
            st->v.*kKeys[k].field = x;
            st->seen |= 1u << k;
            return 1;
        }
    }
    st->err = std::string("unknown key '") + name + "'";
    return 0;
}

}  // namespace

bool read_vehicle(const char *path, Vehicle *out, std::string *err)
{
    IniState st;
    const int rc = ini_parse(path, on_entry, &st);
    if (rc < 0) {
        *err = std::string(path) + ": cannot open";
        return false;
    }
    if (rc > 0) {
        *err = std::string(path) + ":" + std::to_string(rc) + ": " +
               (st.err.empty() ? std::string("syntax error") : st.err);
        return false;
    }
    for (unsigned k = 0; k < kNumKeys; ++k) {
        if (!(st.seen & (1u << k))) {
            *err = std::string(path) + ": missing key '" + kKeys[k].name + "'";
            return false;
        }
    }
    const Vehicle &v = st.v;
    if (!(v.mass > 0 && v.wheelbase > 0 && v.track > 0 && v.cg_behind_front > 0 &&
          v.cg_behind_front < v.wheelbase && v.cg_height > 0 && v.ixx > 0 && v.iyy > 0 &&
          v.izz > 0 && v.mu_x > 0 && v.mu_y > 0)) {
        *err = std::string(path) + ": values out of range (all positive, 0 < a < L)";
        return false;
    }
    *out = v;
    return true;
}

}  // namespace bumpsim
