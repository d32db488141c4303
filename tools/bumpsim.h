// Rigid-tricycle road-bump simulation with ODE (the paper's Fig. 16
// experiment without suspension): the validation of the FSA's
// constant-speed limit. Independent of the fsa core: its own vehicle
// reader, its own analytic terrain, its own dynamics (ODE).
//
// Model (docs/results.md, "Rigid-body validation"):
//  - one rigid body: mass m and principal inertias Ixx, Iyy, Izz at the CG,
//    body axes x forward, y left, z up (docs/model.md §Frames);
//  - three wheels of zero radius, body-fixed points h below the CG: front
//    a ahead of the CG on the centre line, rear left/right b = L - a behind
//    it at +-T/2 (the FSA's contact model: "r_w ignored"); or, with
//    wheel_radius r > 0, three rigid balls of radius r centred h - r below
//    the CG at those places (docs/model.md §Wheels), each touching the
//    analytic ground where the ball meets it: the contact found every step
//    by maximising z(q) + sqrt(r^2 - |q - centre|^2) over the ball's reach
//    (a dense 1-D search across the bump profile, then Newton on the
//    analytic derivatives; a side slope folds in exactly), the normal the
//    ground's there, the contact row and the lateral friction row at that
//    point. The balls do not spin (no longitudinal friction: a free wheel
//    whose normal force passes through its centre);
//  - the terrain is the analytic cosine bump of fsa-scene road-bump,
//    z = H/2 (1 + cos(2 pi x / W)) for |x| < W/2, else 0, uniform across
//    the path; each wheel's contact is generated every step from the
//    analytic height and normal under it (no heightfield, no facets);
//  - contacts are ODE contact joints: unilateral normal row, stiff
//    (ERP, CFM ~ rigid), with a signed Baumgarte term through
//    dContactMotionN so a pressed wheel that drifts a hair above the
//    curved surface is pulled back while a wheel that wants to leave the
//    ground does; no longitudinal friction row (wheels roll freely), a
//    lateral one bounded by mu_y N;
//  - the speed is held by a PI controller on the tractive force; the force
//    is applied at the three contacts along the surface tangent, shared in
//    proportion to the wheels' normal loads (so an unloaded wheel carries
//    no traction: friction at the contacts, as in the FSA), or (ablation)
//    at the CG along the velocity;
//  - the held speed is the CG's 3-D speed, the FSA's sd (ablation: the
//    horizontal speed).
//
// Scenes for the exact 3-D model (include/fsa/exact3d.h; docs/results.md,
// "Exact 3-D vs quasi-3D: ODE validation"), on the same machinery:
//  - the ground generalises to the bump on a plane tilted by a side slope
//    (Ground; slope 0 and bump height 0: level ground);
//  - circle: a kinematic tricycle (front wheel steered, rear wheels fixed)
//    on a level circle of CG radius rho at constant speed; the front
//    wheel's rolling direction is steered by beta = atan(L / R_r), R_r =
//    sqrt(rho^2 - b^2) the rear axle's radius, so the body heading is not
//    the CG's tangent: the CG slips sideways by delta = asin(b / rho);
//  - slope: straight along the contour of a side slope, braking at a
//    constant deceleration D, the braking force shared by normal load;
//  - friction is a box per wheel in its own (rolling, lateral) axes: the
//    lateral ODE row |F_w| <= mu_y N (here a force limit from the step
//    before's N, so that it follows the load transfer; bumpsim.cpp
//    "Lateral"), the applied traction or braking share |F_l| <= mu_x N
//    (checked, not enforced): the circumscribed 4-pyramid of the FSA
//    models (exact3d.h FSA_X3_CIRCUMSCRIBED, 4 sides), with the front
//    wheel's axes steered;
//  - a wheel lifts when its normal force falls to lift_tol of its static
//    value on level ground; the vehicle slides when a touching wheel's
//    contact point moves sideways faster than slip_tol, or when the
//    traction or braking share exceeds mu_x N (then every wheel does, the
//    share being proportional to N).
#ifndef FSA_TOOLS_BUMPSIM_H
#define FSA_TOOLS_BUMPSIM_H

#include <cmath>
#include <string>
#include <vector>

namespace bumpsim {

enum { FRONT = 0, REAR_LEFT = 1, REAR_RIGHT = 2, WHEELS = 3 };

struct Vehicle {
    double mass = 300.0;            // kg
    double wheelbase = 1.6;         // L, front contact to rear axle, m
    double track = 1.2;             // T, m
    double cg_behind_front = 0.8;   // a, m
    double cg_height = 0.6;         // h above the contact plane, m
    double ixx = 50.0, iyy = 80.0, izz = 90.0;  // kg m^2
    double mu_x = 0.8, mu_y = 0.7;
    double v_max = 10.0;            // m/s (read, unused)
    double wheel_radius = 0.0;      // r, m (optional key; 0: point wheels)
};

struct Vec3 {
    double x, y, z;
};

struct Bump {
    double height = 0.1;  // H, m
    double width = 0.5;   // W, m
    double z(double x) const;    // surface height, m
    double dzdx(double x) const; // slope
};

// The analytic ground: the bump (uniform across y) on a plane rising
// towards +y at the side slope angle: z = bump.z(x) + y tan(side_slope).
// Virtual so that a closed-loop tool can put the vehicle on any terrain
// (fsa-drive: a heightmap); every scene here uses this analytic one.
struct Ground {
    Bump bump;
    double side_slope = 0.0;     // rad, in (-pi/2, pi/2)
    Ground() = default;
    Ground(const Ground &) = default;
    Ground &operator=(const Ground &) = default;
    virtual ~Ground() = default;
    virtual double z(double x, double y) const;       // m
    virtual Vec3 normal(double x, double y) const;    // upward unit normal
};

enum class Drive { Contacts, Cg };
enum class Hold { Path, Horizontal };

struct Options {
    double dt = 1e-4;        // s
    double erp = 0.2;        // per-step correction of the contact gap
    double cfm = 1e-9;       // ODE constraint force mixing (stiff)
    double gap = 2e-3;       // a contact exists while the gap is < gap, m
    double tau = 2e-3;       // speed loop time constant, s
    Drive drive = Drive::Contacts;
    Hold hold = Hold::Path;
    double lift_tol = 1e-3;  // lift-off: normal force <= lift_tol * static
    // Bump runs: only a wheel whose contact lies within |x| <= lift_zone
    // (m) is watched for lift-off (n_min too): W/4 keeps to the convex
    // crest, leaving out the impacts of ball wheels at the kinks of the
    // bump's concave toes (docs/model.md §Wheels). Default: everywhere.
    double lift_zone = INFINITY;
    double slip_tol = 1e-3;  // slide: lateral contact velocity > slip_tol, m/s
};

// One pass over the bump at a constant target speed.
struct Result {
    double v = 0.0;                 // target speed, m/s
    double n_min[WHEELS] = {0, 0, 0};     // min normal force / static value
    double x_at_min[WHEELS] = {0, 0, 0};  // x of that wheel's contact there, m
    bool lifted[WHEELS] = {false, false, false};  // n_min <= lift_tol
    double speed_dev = 0.0;         // max |held speed - v| / v before any lift-off
    double accel_dev = 0.0;         // max |d(held speed)/dt| (1 ms mean) before any lift-off, m/s^2
    double friction_use = 0.0;      // max |traction| / sum N (needs <= mu_x) before any lift-off
    long steps = 0;
};

// Static normal forces on level ground, N.
double static_normal(const Vehicle &v, int wheel);

// Simulate from the front wheel 0.3 m before the bump until the rear
// wheels are 0.1 m past it (front_only: until the front wheel is, or a
// wheel lifts off). Trace, if not null, gets one row every `every` steps:
// t, x_cg, z_cg, pitch, speed, n_front, n_rl, n_rr (normalised), traction.
Result run(const Vehicle &veh, const Bump &bump, double v, const Options &opt,
           bool front_only, std::vector<std::vector<double>> *trace = nullptr,
           int every = 10);

// Lowest speed in [lo, hi] at which `wheel` (FRONT, or REAR_LEFT for the
// rear axle) lifts off, by bisection to rel_tol; hi if it never does.
double liftoff_speed(const Vehicle &veh, const Bump &bump, int wheel, const Options &opt,
                     double lo, double hi, double rel_tol = 1e-4);

// ------------------------------------------------------------------
// Tip and slide scenes (circle, side slope braking).

// What one run of a scene did (observed from settle_s on; a run stops at
// its first lift or slide).
struct Outcome {
    double n_min[WHEELS] = {0, 0, 0};      // min normal force / static on level ground
    bool lifted[WHEELS] = {false, false, false};
    // Judged only while no wheel has lifted (a tip comes first):
    double slip_max[WHEELS] = {0, 0, 0};   // max |lateral contact velocity|, m/s
    bool slid_lateral = false;             // some slip_max > slip_tol
    bool slid_long = false;                // traction or braking share > mu_x N
    double friction_use = 0.0;             // max |traction or braking| / sum N
    double speed_dev = 0.0;                // circle: max |speed - v| / v
    bool failed() const;                   // lifted or slid
};

// Level circle of CG radius rho (m, > b), turning left, at constant CG
// speed v (m/s) for duration_s, observed after settle_s. (Settling: the
// first step carries only the static loads, as ODE's friction rows hold
// the contacts' lateral velocity at zero along the step's old
// directions, so the turn's lateral force and its load transfer start on
// the second; and softer contacts than the default CFM ring at the
// start, placed on the ground without load.)
Outcome circle_run(const Vehicle &veh, double rho, double v, const Options &opt,
                   double settle_s = 0.05, double duration_s = 0.5);

// Along the contour of a side slope (rad; the ground rises to the
// vehicle's left), starting at v0 m/s and rolling freely for settle_s,
// then at a constant path acceleration sdd m/s^2 (< 0: braking): the
// force m sdd ramped up in ramp_s, then held for 0.5 s or until braking
// has brought the speed to v0 / 4. Observed after settle_s.
Outcome slope_run(const Vehicle &veh, double slope, double v0, double sdd, const Options &opt,
                  double settle_s = 0.05, double ramp_s = 0.05);

// A scene's limit: the lowest value in [lo, hi] (speed or deceleration) at
// which the run fails, by bisection to rel_tol; hi (and failed() false in
// `at`) if it never does in range. `at` is the first failing run above it.
struct Limit {
    double value = 0.0;
    Outcome at;
    const char *event() const;   // "tip", "slide" or "none"
    // The wheel that lifted (lowest n_min) or slid sideways (largest
    // slip_max), WHEELS for a longitudinal slide (every wheel), -1 none.
    int wheel() const;
};
Limit circle_limit(const Vehicle &veh, double rho, const Options &opt, double lo, double hi,
                   double rel_tol = 1e-4);
// braking: the limit of -sdd (slope_run with sdd = -value), else of sdd.
Limit slope_limit(const Vehicle &veh, double slope, double v0, bool braking, const Options &opt,
                  double lo, double hi, double rel_tol = 1e-4);

// A fresh Outcome: n_min at +infinity, nothing lifted or slid.
Outcome fresh_outcome();

// ------------------------------------------------------------------
// The same rigid tricycle for a caller's own loop (fsa-drive, the closed
// loop with the governor): any Ground, a force and a steering angle per
// step, the lateral rows from the step before's loads (as circle and
// slope, where lateral forces move load). Not copyable.
class Plant {
public:
    Plant(const Vehicle &veh, const Ground &ground, const Options &opt);
    ~Plant();
    Plant(const Plant &) = delete;
    Plant &operator=(const Plant &) = delete;
    // On the ground at CG track (x, y), heading psi (rad), speed v (m/s)
    // along the heading, no rotation.
    void place(double x, double y, double psi, double v);
    // At rest in the pose R (body -> world, R[i][j]: row i, column j; the
    // columns the body axes) with the CG at c, world: a caller's own
    // three-contact pose (fsa-drive: the core's, so that every wheel
    // touches at once and none drops onto the ground).
    void place_pose(const double R[3][3], const Vec3 &c);
    // One step of opt.dt: force (N, + forward) along the wheels' rolling
    // directions shared by load (Options::drive), front wheel steered by
    // steer (rad, + left).
    void step(double force, double steer);
    // Fold this step into out (lift-off, lateral slip, friction use of
    // force): the scenes' observer.
    void observe(double force, Outcome *out) const;
    Vec3 cg() const;               // CG position, world, m
    Vec3 velocity() const;         // CG velocity, world, m/s
    Vec3 forward() const;          // body x axis, world (unit)
    Vec3 up() const;               // body z axis, world (unit)
    double yaw_rate() const;       // about world z, rad/s
    double speed() const;          // the held speed (Options::hold), m/s
    double normal(int wheel) const;  // last step's normal force, N

private:
    struct Impl;
    Impl *impl_;
};

// Read the [vehicle] section (keys as data/vehicle.ini). Returns false and
// sets err ("FILE:LINE: problem" or "FILE: problem") on failure.
bool read_vehicle(const char *path, Vehicle *out, std::string *err);

}  // namespace bumpsim

#endif
