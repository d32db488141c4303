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

constexpr double kG0 = 9.80665;  // docs/model.md §Frames
constexpr double kPi = 3.14159265358979323846;
constexpr double kLeadIn = 0.3;   // front wheel starts this far before the bump, m
constexpr double kSettle = 0.1;   // ... and is recorded from this far before it, m
constexpr double kRunOut = 0.1;   // stop this far past the bump, m
constexpr double kLateralCfm = 1e-9;  // CFM of the lateral rows in Lateral::PreviousLoad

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

Vec3 operator+(const Vec3 &p, const Vec3 &q) { return {p.x + q.x, p.y + q.y, p.z + q.z}; }
Vec3 operator*(double s, const Vec3 &p) { return {s * p.x, s * p.y, s * p.z}; }
double dot(const Vec3 &p, const Vec3 &q) { return p.x * q.x + p.y * q.y + p.z * q.z; }
Vec3 cross(const Vec3 &p, const Vec3 &q)
{
    return {p.y * q.z - p.z * q.y, p.z * q.x - p.x * q.z, p.x * q.y - p.y * q.x};
}
Vec3 unit(const Vec3 &p) { return (1.0 / std::sqrt(dot(p, p))) * p; }
// p without its component along the unit vector n, normalised.
Vec3 tangent(const Vec3 &p, const Vec3 &n) { return unit(p + (-dot(p, n)) * n); }

Vec3 body_point(dBodyID b, const Vec3 &r)
{
    dVector3 p;
    dBodyGetRelPointPos(b, r.x, r.y, r.z, p);
    return {p[0], p[1], p[2]};
}

// Body axis k (0 x, 1 y, 2 z) in world coordinates.
Vec3 body_axis(dBodyID b, int k)
{
    const dReal *R = dBodyGetRotation(b);  // row-major 3x4
    return {R[k], R[4 + k], R[8 + k]};
}

// Body-frame offsets of the wheels (their centres) from the CG.
void wheel_offsets(const Vehicle &v, Vec3 r[WHEELS])
{
    const double a = v.cg_behind_front, b = v.wheelbase - v.cg_behind_front;
    const double z = -(v.cg_height - v.wheel_radius);
    r[FRONT] = {a, 0.0, z};
    r[REAR_LEFT] = {-b, 0.5 * v.track, z};
    r[REAR_RIGHT] = {-b, -0.5 * v.track, z};
}

// ZYX Euler pitch of the body (nose up negative, as fsa-analyze).
double body_pitch(dBodyID b)
{
    const dReal *R = dBodyGetRotation(b);  // row-major 3x4
    return std::atan2(-R[8], std::sqrt(R[0] * R[0] + R[4] * R[4]));
}

// PI on the tractive force, critically damped for an effective mass m
// with time constant tau: the speed hold of every scene.
class SpeedHold {
public:
    SpeedHold(double mass, double tau) : kp_(mass / tau), ki_(mass / (4.0 * tau * tau)) {}
    // The force (N) for the next step from the speed error e (m/s).
    double update(double e, double dt)
    {
        integ_ += e * dt;
        return kp_ * e + ki_ * integ_;
    }

private:
    double kp_, ki_, integ_ = 0.0;
};

// How the lateral row |F_w| <= mu_y N gets its N.
//  - OdeApprox1 (the bump): dContactApprox1, mu2 scaled by the normal
//    force ODE has when the friction row enters its LCP, before the
//    lateral forces' own load transfer. Right where no lateral force
//    moves load (the bump's are zero by symmetry), robust at impacts.
//  - PreviousLoad (circle, slope): mu2 a force limit, mu_y times the
//    step before's N. Needed where the lateral forces move load: with
//    OdeApprox1 the inner rear wheel on a circle kept 1.9 mu_y N
//    sideways. The lag of one step is harmless for these slowly varying
//    loads; at the bump's impacts it made ODE's LCP fail.
enum class Lateral { OdeApprox1, PreviousLoad };

// One ODE world holding the rigid tricycle on the analytic ground (the
// model of bumpsim.h). Each step makes the wheels' contact joints from
// the ground under them and applies the speed-holding or braking force.
class Sim {
public:
    Sim(const Vehicle &veh, const Ground &ground, const Options &opt, Lateral lateral);
    ~Sim();
    Sim(const Sim &) = delete;
    Sim &operator=(const Sim &) = delete;

    // Stand on the ground at (x, y) with heading psi (rad from +x), the
    // contact plane on the ground there; CG velocity vel and angular
    // velocity omega (world, SI).
    void place(double x, double y, double psi, const Vec3 &vel, const Vec3 &omega);
    // One time step. force (N, + forward) acts along the wheels' rolling
    // directions, the front one steered by steer (rad, + left), shared by
    // the normal loads of the step before (Drive::Contacts: an unloaded
    // wheel carries none, friction at the contacts as in the FSA), or at
    // the CG along the velocity (Drive::Cg).
    void step(double force, double steer);

    dBodyID body() const { return body_; }
    double normal(int i) const { return n_now_[i]; }  // last step, N (may be < 0 by a hair)
    bool touching(int i) const { return touching_[i]; }
    // The wheel's contact point at the last step (r = 0: its body point).
    Vec3 contact(int i) const { return veh_.wheel_radius > 0.0 ? q_[i] : p_[i]; }
    double load_sum() const { return n_sum_; }        // loads that shared the force, N
    double lateral_slip(int i) const;                 // contact velocity along w_i, m/s
    double speed() const;                             // the held speed (Options::hold), m/s

private:
    void make_contact(int i, double steer, dJointFeedback *fb);
    void ball_contact(int i, double steer, dJointFeedback *fb);
    void joint(int i, double depth, const Vec3 &at, dJointFeedback *fb);
    void apply(double force);

    const Vehicle &veh_;
    const Ground &ground_;
    const Options &opt_;
    const Lateral lateral_;
    dWorldID world_;
    dBodyID body_;
    dJointGroupID group_;
    Vec3 r_[WHEELS];                  // wheel offsets, body frame
    Vec3 p_[WHEELS] = {}, n_[WHEELS] = {};  // wheel point (centre) and ground normal, world
    Vec3 q_[WHEELS] = {};                   // ball wheels: the contact point, world
    Vec3 l_[WHEELS] = {};                   // rolling direction on the ground, world
    bool touching_[WHEELS] = {false, false, false};
    double n_prev_[WHEELS], n_now_[WHEELS] = {0, 0, 0}, n_sum_ = 0.0;
};

Sim::Sim(const Vehicle &veh, const Ground &ground, const Options &opt, Lateral lateral)
    : veh_(veh), ground_(ground), opt_(opt), lateral_(lateral)
{
    ensure_ode();
    wheel_offsets(veh, r_);
    for (int i = 0; i < WHEELS; ++i) {
        n_prev_[i] = static_normal(veh, i);
    }
    world_ = dWorldCreate();
    dWorldSetGravity(world_, 0.0, 0.0, -kG0);
    dWorldSetERP(world_, opt.erp);
    dWorldSetCFM(world_, opt.cfm);
    dWorldSetContactSurfaceLayer(world_, 0.0);
    dWorldSetContactMaxCorrectingVel(world_, dInfinity);
    body_ = dBodyCreate(world_);
    dMass mass;
    dMassSetParameters(&mass, veh.mass, 0, 0, 0, veh.ixx, veh.iyy, veh.izz, 0, 0, 0);
    dBodySetMass(body_, &mass);
    dBodySetGyroscopicMode(body_, 1);
    group_ = dJointGroupCreate(0);
}

Sim::~Sim()
{
    dJointGroupDestroy(group_);
    dBodyDestroy(body_);
    dWorldDestroy(world_);
}

void Sim::place(double x, double y, double psi, const Vec3 &vel, const Vec3 &omega)
{
    const Vec3 n = ground_.normal(x, y);
    const Vec3 ex = tangent({std::cos(psi), std::sin(psi), 0.0}, n), ey = cross(n, ex);
    dMatrix3 R = {ex.x, ey.x, n.x, 0.0, ex.y, ey.y, n.y, 0.0, ex.z, ey.z, n.z, 0.0};
    const Vec3 c = Vec3{x, y, ground_.z(x, y)} + veh_.cg_height * n;
    dBodySetRotation(body_, R);
    dBodySetPosition(body_, c.x, c.y, c.z);
    dBodySetLinearVel(body_, vel.x, vel.y, vel.z);
    dBodySetAngularVel(body_, omega.x, omega.y, omega.z);
}

// Wheel i's contact joint from the analytic ground under it, if the gap
// is below opt.gap.
void Sim::make_contact(int i, double steer, dJointFeedback *fb)
{
    p_[i] = body_point(body_, r_[i]);
    if (veh_.wheel_radius > 0.0) {
        ball_contact(i, steer, fb);
        return;
    }
    n_[i] = ground_.normal(p_[i].x, p_[i].y);
    const double st = i == FRONT ? steer : 0.0;
    l_[i] = tangent(std::cos(st) * body_axis(body_, 0) + std::sin(st) * body_axis(body_, 1), n_[i]);
    // gap along the normal, first order (exact on a plane; on the bump the
    // curvature term is ~kappa*gap^2, below 1e-9 m)
    const double depth = (ground_.z(p_[i].x, p_[i].y) - p_[i].z) * n_[i].z;
    joint(i, depth, p_[i] + depth * n_[i], fb);
}

// The ball wheel i (centre p_[i]) on the ground: its contact q maximises
// phi = z(q) + sqrt(r^2 - |q - centre|^2). On z = f(x) + y tan(s) the best
// lateral offset for a given dx is dy = t rho / k (rho = sqrt(r^2 - dx^2),
// t = tan(s), k = sqrt(1 + t^2)), leaving a 1-D search over dx:
// f(x + dx) + k rho. Global: 401 samples; then Newton on the analytic
// derivatives from the best one. The gap is C - centre.z along n (first
// order, as the point wheel's).
void Sim::ball_contact(int i, double steer, dJointFeedback *fb)
{
    const double r = veh_.wheel_radius, t = std::tan(ground_.side_slope);
    const double k = std::sqrt(1.0 + t * t);
    const Vec3 c = p_[i];
    const Bump &bp = ground_.bump;
    auto phi = [&](double dx) { return bp.z(c.x + dx) + k * std::sqrt(r * r - dx * dx); };
    const int n = 400;
    double best = -INFINITY, dx = 0.0;
    for (int j = 1; j < n; ++j) {
        const double d = r * (2.0 * j / n - 1.0), f = phi(d);
        if (f > best) {
            best = f;
            dx = d;
        }
    }
    for (int it = 0; it < 30; ++it) {  // Newton on phi'(dx) = 0
        const double rho = std::sqrt(r * r - dx * dx), x = c.x + dx, h = 1e-6;
        const double g = bp.dzdx(x) - k * dx / rho;
        const double gg = (bp.dzdx(x + h) - bp.dzdx(x - h)) / (2.0 * h) - k * r * r / (rho * rho * rho);
        if (!(gg < 0.0)) {
            break;
        }
        double step = -g / gg, nx = dx + step;
        if (std::fabs(nx) >= r) {
            nx = 0.5 * (dx + (nx > 0 ? r : -r));
        }
        if (phi(nx) < phi(dx) - 1e-15) {
            break;
        }
        dx = nx;
        if (std::fabs(step) < 1e-13) {
            break;
        }
    }
    const double rho = std::sqrt(r * r - dx * dx), dy = t * rho / k;
    const Vec3 q = {c.x + dx, c.y + dy, ground_.z(c.x + dx, c.y + dy)};
    n_[i] = ground_.normal(q.x, q.y);
    const double st = i == FRONT ? steer : 0.0;
    l_[i] = tangent(std::cos(st) * body_axis(body_, 0) + std::sin(st) * body_axis(body_, 1), n_[i]);
    const double depth = (phi(dx) + c.y * t - c.z) * n_[i].z;
    q_[i] = q;
    joint(i, depth, q, fb);
}

// The contact joint of wheel i at world point at (on the ground), gap
// -depth along n_[i]: none beyond opt.gap.
void Sim::joint(int i, double depth, const Vec3 &at, dJointFeedback *fb)
{
    touching_[i] = depth > -opt_.gap;
    if (!touching_[i]) {
        return;
    }
    dContact c;
    std::memset(&c, 0, sizeof c);
    c.surface.mode = dContactMu2 | dContactFDir1 | dContactMotionN;
    c.surface.mu = 0.0;  // free rolling: no longitudinal friction row
    if (lateral_ == Lateral::PreviousLoad) {
        c.surface.mu2 = veh_.mu_y * n_prev_[i];  // N; no load, no lateral row
        // The row's own CFM, rigid whatever --cfm says: a friction row's
        // CFM lets the contact creep sideways at CFM/dt m/s per N of
        // impulse (at 1e-5, 5 mm/s under the circle's 500 N, which the
        // slide test would take for sliding).
        c.surface.mode |= dContactSlip2;
        c.surface.slip2 = kLateralCfm;
    } else {
        c.surface.mode |= dContactApprox1;
        c.surface.mu2 = veh_.mu_y;
    }
    c.surface.motionN = opt_.erp / opt_.dt * depth;  // signed Baumgarte term
    c.geom.pos[0] = at.x;
    c.geom.pos[1] = at.y;
    c.geom.pos[2] = at.z;
    c.geom.normal[0] = n_[i].x;
    c.geom.normal[1] = n_[i].y;
    c.geom.normal[2] = n_[i].z;
    c.geom.depth = 0.0;  // all of the correction is in motionN
    c.fdir1[0] = l_[i].x;
    c.fdir1[1] = l_[i].y;
    c.fdir1[2] = l_[i].z;
    dJointID j = dJointCreateContact(world_, group_, &c);
    dJointAttach(j, body_, nullptr);
    dJointSetFeedback(j, fb);
}

void Sim::apply(double force)
{
    n_sum_ = 0.0;
    for (int i = 0; i < WHEELS; ++i) {
        n_sum_ += touching_[i] ? n_prev_[i] : 0.0;
    }
    if (opt_.drive == Drive::Contacts) {
        for (int i = 0; i < WHEELS && n_sum_ > 0.0; ++i) {
            if (touching_[i] && n_prev_[i] > 0.0) {
                const Vec3 f = (force * n_prev_[i] / n_sum_) * l_[i];
                const Vec3 at = contact(i);  // friction acts at the contact
                dBodyAddForceAtPos(body_, f.x, f.y, f.z, at.x, at.y, at.z);
            }
        }
        return;
    }
    const dReal *lv = dBodyGetLinearVel(body_);
    const double sp = std::sqrt(lv[0] * lv[0] + lv[1] * lv[1] + lv[2] * lv[2]);
    if (sp > 0.0) {
        dBodyAddForce(body_, force * lv[0] / sp, force * lv[1] / sp, force * lv[2] / sp);
    }
}

void Sim::step(double force, double steer)
{
    dJointFeedback fb[WHEELS];
    for (int i = 0; i < WHEELS; ++i) {
        make_contact(i, steer, &fb[i]);
    }
    apply(force);
    dWorldStep(world_, opt_.dt);
    for (int i = 0; i < WHEELS; ++i) {
        n_now_[i] = touching_[i] ? fb[i].f1[0] * n_[i].x + fb[i].f1[1] * n_[i].y +
                                       fb[i].f1[2] * n_[i].z
                                 : 0.0;
        n_prev_[i] = n_now_[i] > 0.0 ? n_now_[i] : 0.0;
    }
    dJointGroupEmpty(group_);
}

double Sim::lateral_slip(int i) const
{
    dVector3 v;
    if (veh_.wheel_radius > 0.0) {
        dBodyGetPointVel(body_, q_[i].x, q_[i].y, q_[i].z, v);
    } else {
        dBodyGetRelPointVel(body_, r_[i].x, r_[i].y, r_[i].z, v);
    }
    return dot({v[0], v[1], v[2]}, cross(n_[i], l_[i]));
}

double Sim::speed() const
{
    const dReal *lv = dBodyGetLinearVel(body_);
    return opt_.hold == Hold::Path ? std::sqrt(lv[0] * lv[0] + lv[1] * lv[1] + lv[2] * lv[2])
                                   : lv[0];
}

// Lowest x in [lo, hi] at which fails(x) (taken monotone), by bisection
// to rel_tol: lo if it fails there, hi if it does not fail at hi.
template <class Fails>
double bisect(const Fails &fails, double lo, double hi, double rel_tol)
{
    if (fails(lo)) {
        return lo;
    }
    if (!fails(hi)) {
        return hi;
    }
    while (hi - lo > rel_tol * hi) {
        const double mid = 0.5 * (lo + hi);
        (fails(mid) ? hi : lo) = mid;
    }
    return 0.5 * (lo + hi);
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

double Ground::z(double x, double y) const { return bump.z(x) + y * std::tan(side_slope); }

Vec3 Ground::normal(double x, double y) const
{
    (void)y;  // uniform in y
    return unit({-bump.dzdx(x), -std::tan(side_slope), 1.0});
}

double static_normal(const Vehicle &v, int wheel)
{
    const double w = v.mass * kG0, L = v.wheelbase, a = v.cg_behind_front;
    return wheel == FRONT ? w * (L - a) / L : 0.5 * w * a / L;
}

Result run(const Vehicle &veh, const Bump &bump, double v, const Options &opt, bool front_only,
           std::vector<std::vector<double>> *trace, int every)
{
    Result res;
    res.v = v;
    for (int i = 0; i < WHEELS; ++i) {
        res.n_min[i] = INFINITY;
    }
    Ground ground;
    ground.bump = bump;
    Sim sim(veh, ground, opt, Lateral::OdeApprox1);
    sim.place(-0.5 * bump.width - kLeadIn - veh.cg_behind_front, 0.0, 0.0, {v, 0.0, 0.0},
              {0.0, 0.0, 0.0});
    Vec3 r[WHEELS];
    wheel_offsets(veh, r);

    SpeedHold hold(veh.mass, opt.tau);
    double force = 0.0;
    const double dist = bump.width + kLeadIn + kRunOut + (front_only ? 0.0 : veh.wheelbase);
    const long max_steps = (long)(10.0 * dist / (v * opt.dt)) + 10000;
    const int avg = 10;  // steps in the accel_dev mean
    std::vector<double> hist(avg + 1, v);
    bool any_lift = false;
    double t = 0.0;

    for (long k = 0; k < max_steps; ++k) {
        sim.step(force, 0.0);
        t += opt.dt;
        res.steps = k + 1;
        const double speed = sim.speed(), e = v - speed;
        force = hold.update(e, opt.dt);
        hist.erase(hist.begin());
        hist.push_back(speed);

        const Vec3 pf = body_point(sim.body(), r[FRONT]), pr = body_point(sim.body(), r[REAR_LEFT]);
        const bool recording = pf.x >= -0.5 * bump.width - kSettle;
        if (recording) {
            for (int i = 0; i < WHEELS; ++i) {
                const double q = sim.normal(i) / static_normal(veh, i);
                if (!(std::fabs(sim.contact(i).x) <= opt.lift_zone)) {
                    continue;  // outside the watched zone
                }
                if (q < res.n_min[i]) {
                    res.n_min[i] = q;
                    res.x_at_min[i] = sim.contact(i).x;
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
                if (sim.load_sum() > 0.0) {
                    res.friction_use = std::fmax(res.friction_use,
                                                 std::fabs(force) / sim.load_sum());
                }
            }
        }
        if (trace != nullptr && k % every == 0) {
            const dReal *pos = dBodyGetPosition(sim.body());
            trace->push_back({t, pos[0], pos[2], body_pitch(sim.body()), speed,
                              sim.normal(0) / static_normal(veh, 0),
                              sim.normal(1) / static_normal(veh, 1),
                              sim.normal(2) / static_normal(veh, 2), force});
        }
        if (front_only ? (pf.x > 0.5 * bump.width + kRunOut || res.lifted[FRONT])
                       : pr.x > 0.5 * bump.width + kRunOut) {
            break;
        }
    }
    return res;
}

double liftoff_speed(const Vehicle &veh, const Bump &bump, int wheel, const Options &opt,
                     double lo, double hi, double rel_tol)
{
    const bool front = wheel == FRONT;
    auto lifts = [&](double v) { return run(veh, bump, v, opt, front).lifted[wheel]; };
    return bisect(lifts, lo, hi, rel_tol);
}

// ------------------------------------------------------------------
// Tip and slide scenes

bool Outcome::failed() const
{
    return lifted[FRONT] || lifted[REAR_LEFT] || lifted[REAR_RIGHT] || slid_lateral || slid_long;
}

const char *Limit::event() const
{
    const bool tip = at.lifted[FRONT] || at.lifted[REAR_LEFT] || at.lifted[REAR_RIGHT];
    return tip ? "tip" : at.slid_lateral || at.slid_long ? "slide" : "none";
}

int Limit::wheel() const
{
    int lift = -1, slip = -1;
    for (int i = 0; i < WHEELS; ++i) {
        if (at.lifted[i] && (lift < 0 || at.n_min[i] < at.n_min[lift])) {
            lift = i;
        }
        if (slip < 0 || at.slip_max[i] > at.slip_max[slip]) {
            slip = i;
        }
    }
    return lift >= 0 ? lift : at.slid_lateral ? slip : at.slid_long ? WHEELS : -1;
}

namespace {

// Fold the state after one step into out: loads and lift first, then
// (while all three wheels carry load: a slide is judged on the whole
// support) the lateral slip of each wheel and the friction the applied
// force needs (its share of wheel i is force N_i / sum N, so |F_l| / N_i
// is the same for every wheel).
void observe(const Sim &sim, const Vehicle &veh, const Options &opt, double force, Outcome *out)
{
    bool lifted = false;
    for (int i = 0; i < WHEELS; ++i) {
        const double q = sim.normal(i) / static_normal(veh, i);
        out->n_min[i] = std::fmin(out->n_min[i], q);
        out->lifted[i] = out->lifted[i] || q <= opt.lift_tol;
        lifted = lifted || out->lifted[i];
    }
    if (lifted) {
        return;
    }
    for (int i = 0; i < WHEELS; ++i) {
        out->slip_max[i] = std::fmax(out->slip_max[i], std::fabs(sim.lateral_slip(i)));
        out->slid_lateral = out->slid_lateral || out->slip_max[i] > opt.slip_tol;
    }
    if (sim.load_sum() > 0.0) {
        out->friction_use = std::fmax(out->friction_use, std::fabs(force) / sim.load_sum());
        out->slid_long = out->slid_long || out->friction_use > veh.mu_x;
    }
}


}  // namespace

Outcome fresh_outcome()
{
    Outcome o;
    for (int i = 0; i < WHEELS; ++i) {
        o.n_min[i] = INFINITY;
    }
    return o;
}

namespace {

// The scene's limit by bisection; `at` keeps the last failing run (the
// final hi), or the run at hi when none fails.
template <class RunAt>
Limit limit_of(const RunAt &run_at, double lo, double hi, double rel_tol)
{
    Limit lim;
    auto fails = [&](double x) {
        const Outcome o = run_at(x);
        if (o.failed() || x == hi) {
            lim.at = o;
        }
        return o.failed();
    };
    lim.value = bisect(fails, lo, hi, rel_tol);
    return lim;
}

}  // namespace

Outcome circle_run(const Vehicle &veh, double rho, double v, const Options &opt, double settle_s,
                   double duration_s)
{
    // Kinematic tricycle about the centre (0, 0): the instantaneous centre
    // lies on the rear axle line, R_r from its midpoint; the CG at (rho, 0)
    // moves north, the body heading is delta to the right of that.
    const double L = veh.wheelbase, b = L - veh.cg_behind_front;
    const double r_rear = std::sqrt(rho * rho - b * b), steer = std::atan(L / r_rear);
    const double delta = std::asin(b / rho);
    Ground level;
    level.bump.height = 0.0;
    Sim sim(veh, level, opt, Lateral::PreviousLoad);
    sim.place(rho, 0.0, 0.5 * kPi - delta, {0.0, v, 0.0}, {0.0, 0.0, v / rho});
    SpeedHold hold(veh.mass, opt.tau);
    Outcome out = fresh_outcome();
    double force = 0.0;
    const long steps = (long)std::ceil((settle_s + duration_s) / opt.dt);
    for (long k = 0; k < steps && !out.failed(); ++k) {
        sim.step(force, steer);
        const double e = v - sim.speed();
        if ((k + 1) * opt.dt >= settle_s) {
            observe(sim, veh, opt, force, &out);
            out.speed_dev = std::fmax(out.speed_dev, std::fabs(e) / v);
        }
        force = hold.update(e, opt.dt);
    }
    return out;
}

Outcome slope_run(const Vehicle &veh, double slope, double v0, double sdd, const Options &opt,
                  double settle_s, double ramp_s)
{
    Ground side;
    side.bump.height = 0.0;
    side.side_slope = slope;
    Sim sim(veh, side, opt, Lateral::PreviousLoad);
    sim.place(0.0, 0.0, 0.0, {v0, 0.0, 0.0}, {0.0, 0.0, 0.0});  // +x is level: the contour
    Outcome out = fresh_outcome();
    const double t_end = settle_s + ramp_s + (-sdd > 1.5 * v0 ? 0.75 * v0 / -sdd : 0.5);
    for (long k = 0; (k + 1) * opt.dt <= t_end && !out.failed(); ++k) {
        const double t = k * opt.dt;
        const double force = veh.mass * sdd * std::fmin(1.0, std::fmax(0.0, t - settle_s) / ramp_s);
        sim.step(force, 0.0);
        if (t + opt.dt >= settle_s) {
            observe(sim, veh, opt, force, &out);
        }
    }
    return out;
}

Limit circle_limit(const Vehicle &veh, double rho, const Options &opt, double lo, double hi,
                   double rel_tol)
{
    return limit_of([&](double v) { return circle_run(veh, rho, v, opt); }, lo, hi, rel_tol);
}

Limit slope_limit(const Vehicle &veh, double slope, double v0, bool braking, const Options &opt,
                  double lo, double hi, double rel_tol)
{
    const double sign = braking ? -1.0 : 1.0;
    return limit_of([&](double a) { return slope_run(veh, slope, v0, sign * a, opt); }, lo, hi,
                    rel_tol);
}

// ------------------------------------------------------------------
// Plant: the Sim behind a header without ODE.

struct Plant::Impl {
    const Vehicle veh;
    const Options opt;
    const Ground &ground;
    Sim sim;
    Impl(const Vehicle &v, const Ground &g, const Options &o)
        : veh(v), opt(o), ground(g), sim(veh, g, opt, Lateral::PreviousLoad) {}
};

Plant::Plant(const Vehicle &veh, const Ground &ground, const Options &opt)
    : impl_(new Impl(veh, ground, opt)) {}

Plant::~Plant() { delete impl_; }

void Plant::place(double x, double y, double psi, double v)
{
    impl_->sim.place(x, y, psi, {v * std::cos(psi), v * std::sin(psi), 0.0}, {0.0, 0.0, 0.0});
    // On curved ground the plane of the CG's normal puts a wheel below the
    // surface (centimetres over a wheelbase), which the contact's Baumgarte
    // term would correct at erp / dt: a launch. Raise the body until no
    // wheel is below the ground; it then settles onto its contacts.
    Vec3 r[WHEELS];
    wheel_offsets(impl_->veh, r);
    double lift = 0.0;
    for (int i = 0; i < WHEELS; ++i) {
        const Vec3 p = body_point(impl_->sim.body(), r[i]);
        lift = std::fmax(lift, impl_->ground.z(p.x, p.y) - p.z);
    }
    const dReal *c = dBodyGetPosition(impl_->sim.body());
    dBodySetPosition(impl_->sim.body(), c[0], c[1], c[2] + lift);
}

void Plant::place_pose(const double R[3][3], const Vec3 &c)
{
    const dMatrix3 m = {R[0][0], R[0][1], R[0][2], 0.0, R[1][0], R[1][1], R[1][2], 0.0,
                        R[2][0], R[2][1], R[2][2], 0.0};
    dBodySetRotation(impl_->sim.body(), m);
    dBodySetPosition(impl_->sim.body(), c.x, c.y, c.z);
    dBodySetLinearVel(impl_->sim.body(), 0.0, 0.0, 0.0);
    dBodySetAngularVel(impl_->sim.body(), 0.0, 0.0, 0.0);
}

void Plant::step(double force, double steer) { impl_->sim.step(force, steer); }

void Plant::observe(double force, Outcome *out) const
{
    bumpsim::observe(impl_->sim, impl_->veh, impl_->opt, force, out);
}

Vec3 Plant::cg() const
{
    const dReal *p = dBodyGetPosition(impl_->sim.body());
    return {p[0], p[1], p[2]};
}

Vec3 Plant::velocity() const
{
    const dReal *v = dBodyGetLinearVel(impl_->sim.body());
    return {v[0], v[1], v[2]};
}

Vec3 Plant::forward() const { return body_axis(impl_->sim.body(), 0); }

Vec3 Plant::up() const { return body_axis(impl_->sim.body(), 2); }

double Plant::yaw_rate() const { return dBodyGetAngularVel(impl_->sim.body())[2]; }

double Plant::speed() const { return impl_->sim.speed(); }

double Plant::normal(int wheel) const { return impl_->sim.normal(wheel); }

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
    {"wheel_radius", &Vehicle::wheel_radius},  // optional (the last)
};
constexpr unsigned kNumKeys = sizeof kKeys / sizeof kKeys[0];
constexpr unsigned kRequiredKeys = kNumKeys - 1;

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
    for (unsigned k = 0; k < kRequiredKeys; ++k) {
        if (!(st.seen & (1u << k))) {
            *err = std::string(path) + ": missing key '" + kKeys[k].name + "'";
            return false;
        }
    }
    const Vehicle &v = st.v;
    if (!(v.mass > 0 && v.wheelbase > 0 && v.track > 0 && v.cg_behind_front > 0 &&
          v.cg_behind_front < v.wheelbase && v.cg_height > 0 && v.ixx > 0 && v.iyy > 0 &&
          v.izz > 0 && v.mu_x > 0 && v.mu_y > 0 && v.wheel_radius >= 0 &&
          v.wheel_radius < v.cg_height)) {
        *err = std::string(path) +
               ": values out of range (all positive, 0 < a < L, 0 <= wheel_radius < cg_height)";
        return false;
    }
    *out = v;
    return true;
}

}  // namespace bumpsim
