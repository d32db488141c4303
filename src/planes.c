/* The three planar projections and the exact reduction of contact-force
 * limits to half-planes in (sdd, sd^2) (see fsa/planes.h; docs/model.md
 * §Planes and §Half-planes). */
#include "fsa/planes.h"
#include "fsa/internal/planes_reserve.h"

#include <math.h>
#include <stddef.h>

/* Friction rows of one plane: at most 4 per contact (box). */
#define MAX_ROWS 8

const char *fsa_plane_name(fsa_plane_id id)
{
    switch (id) {
    case FSA_PLANE_PITCH: return "pitch";
    case FSA_PLANE_ROLL: return "roll";
    case FSA_PLANE_YAW: return "yaw";
    default: return "none";
    }
}

/* ---- Projection onto a plane (docs/model.md §Planes) ------------------ */

typedef struct frame2 {
    fsa_vec3 ea, eb; /* plane axes in world coords; ea x eb = rotation axis */
} frame2;

static fsa_vec2 project(const frame2 *f, fsa_vec3 p)
{
    fsa_vec2 r;
    r.a = fsa_v3_dot(f->ea, p);
    r.b = fsa_v3_dot(f->eb, p);
    return r;
}

static fsa_vec2 v2(double a, double b)
{
    fsa_vec2 r;
    r.a = a;
    r.b = b;
    return r;
}

/* Projected, renormalised normal; 0 if it vanishes (normal along the
 * plane's axis: the plane cannot carry that contact). */
static int project_normal(const frame2 *f, fsa_vec3 n, fsa_vec2 *out)
{
    fsa_vec2 p = project(f, n);
    double len = fsa_v2_norm(p);
    if (!(len > 1e-6)) {
        return 0;
    }
    len = 1.0 / len;
    *out = v2(p.a * len, p.b * len);
    return 1;
}

/* A cone contact at world point p with world normal n. */
static int cone_contact(const frame2 *f, fsa_vec3 c, fsa_vec3 p, fsa_vec3 n, double mu,
                        fsa_plane_contact *out)
{
    fsa_vec2 nn;
    if (!project_normal(f, n, &nn)) {
        return 0;
    }
    out->r = project(f, fsa_v3_sub(p, c));
    out->d1 = nn;
    out->d2 = v2(-nn.b, nn.a);
    out->mu1 = 0.0;
    out->mu2 = mu;
    out->load_n = 0.0;
    return 1;
}

/* A box contact with rolling direction (cos beta, sin beta) from e_a. */
static void box_contact(const frame2 *f, fsa_vec3 c, fsa_vec3 p, double cos_beta, double sin_beta,
                        const fsa_vehicle *v, double load_n, fsa_plane_contact *out)
{
    out->r = project(f, fsa_v3_sub(p, c));
    out->d1 = v2(cos_beta, sin_beta);
    out->d2 = v2(-sin_beta, cos_beta);
    out->mu1 = v->mu_x;
    out->mu2 = v->mu_y;
    out->load_n = load_n;
}

static void plane_axes(const fsa_mat3 *r, fsa_plane_id id, frame2 *f)
{
    fsa_vec3 ex = fsa_m3_col(r, 0), ey = fsa_m3_col(r, 1), ez = fsa_m3_col(r, 2);
    switch (id) {
    case FSA_PLANE_PITCH: f->ea = ez; f->eb = ex; break; /* axis e_y */
    case FSA_PLANE_ROLL: f->ea = ey; f->eb = ez; break;  /* axis e_x */
    default: f->ea = ex; f->eb = ey; break;              /* axis e_z */
    }
}

static fsa_status build_contacts(const fsa_vehicle *v, const fsa_pose *ps, fsa_plane_id id,
                                 const frame2 *f, double w_s_z, fsa_plane_problem *out)
{
    fsa_plane_contact *c0 = &out->contact[0], *c1 = &out->contact[1];
    fsa_vec3 rear;
    if (id == FSA_PLANE_ROLL) {
        out->friction = FSA_FRICTION_CONE;
        return cone_contact(f, ps->c, ps->contact[FSA_WHEEL_RL], ps->normal[FSA_WHEEL_RL], v->mu_y, c0) &&
                       cone_contact(f, ps->c, ps->contact[FSA_WHEEL_RR], ps->normal[FSA_WHEEL_RR], v->mu_y, c1)
                   ? FSA_OK : FSA_E_DEGENERATE;
    }
    rear = fsa_v3_scale(fsa_v3_add(ps->contact[FSA_WHEEL_RL], ps->contact[FSA_WHEEL_RR]), 0.5);
    if (id == FSA_PLANE_YAW) {
        /* Normal load m g_k / 2 per wheel, g_k = -g . e_z (paper eq. 21;
         * less a load reserve: fsa_plane_build_reserved); the front wheel
         * steered by the kinematic bicycle's beta, tan(beta) = L W_s.z:
         * cos and sin of atan(t) without trigonometry. */
        double g_k = FSA_G0 * ps->R.m[2][2], t = v->wheelbase_m * w_s_z;
        double cos_beta = 1.0 / sqrt(1.0 + t * t);
        box_contact(f, ps->c, ps->contact[FSA_WHEEL_F], cos_beta, t * cos_beta, v,
                    0.5 * v->mass_kg * g_k, c0);
        box_contact(f, ps->c, rear, 1.0, 0.0, v, 0.5 * v->mass_kg * g_k, c1);
        out->friction = FSA_FRICTION_BOX;
        return FSA_OK;
    }
    out->friction = FSA_FRICTION_CONE;
    return cone_contact(f, ps->c, ps->contact[FSA_WHEEL_F], ps->normal[FSA_WHEEL_F], v->mu_x, c0) &&
                   cone_contact(f, ps->c, rear,
                                fsa_v3_unit(fsa_v3_add(ps->normal[FSA_WHEEL_RL], ps->normal[FSA_WHEEL_RR])),
                                v->mu_x, c1)
               ? FSA_OK : FSA_E_DEGENERATE;
}

/* The problem without a load reserve (fsa_plane_build_plain): inline, so
 * that fsa_plane_build's own copy costs no call. */
static inline fsa_status build_plain(const fsa_vehicle *v, const fsa_path_point *pt,
                                     fsa_plane_id id, fsa_plane_problem *out)
{
    frame2 f;
    plane_axes(&pt->pose.R, id, &f);
    out->mass_kg = v->mass_kg;
    out->inertia_kgm2 = id == FSA_PLANE_PITCH ? v->iyy_kgm2
                        : id == FSA_PLANE_ROLL ? v->ixx_kgm2 : v->izz_kgm2;
    out->t = project(&f, pt->t);
    out->k = project(&f, pt->k);
    out->g = project(&f, fsa_v3(0.0, 0.0, -FSA_G0));
    /* The rate about the plane's rotation axis: pitch e_y, roll e_x, yaw e_z. */
    out->w_s = id == FSA_PLANE_PITCH ? pt->w_s.y : id == FSA_PLANE_ROLL ? pt->w_s.x : pt->w_s.z;
    out->w_ss = id == FSA_PLANE_PITCH ? pt->w_ss.y : id == FSA_PLANE_ROLL ? pt->w_ss.x : pt->w_ss.z;
    out->q_reserve = fsa_v3(0.0, 0.0, 0.0);
    return build_contacts(v, &pt->pose, id, &f, pt->w_s.z, out);
}

fsa_status fsa_plane_build_plain(const fsa_vehicle *v, const fsa_path_point *pt, fsa_plane_id id,
                                 fsa_plane_problem *out)
{
    return build_plain(v, pt, id, out);
}

fsa_status fsa_plane_build(const fsa_vehicle *v, const fsa_path_point *pt, fsa_plane_id id,
                           fsa_plane_problem *out)
{
    if (v == NULL || pt == NULL || out == NULL || (unsigned)id >= (unsigned)FSA_PLANES) {
        return FSA_E_ARG;
    }
    /* A load reserve is folded in by its own unit, so that none of it
     * costs the build without one. */
    return v->load_reserve > 0.0 ? fsa_plane_build_reserved(v, pt, id, out)
                                 : build_plain(v, pt, id, out);
}

/* ---- Reduction to half-planes (docs/model.md §Half-planes) ----------- */

/* E (3x4) by columns: each contact's force-basis vectors. */
static void build_e(const fsa_plane_problem *pp, fsa_vec3 col[4])
{
    int i;
    for (i = 0; i < 2; ++i) {
        const fsa_plane_contact *c = &pp->contact[i];
        col[2 * i] = fsa_plane_e_column(c, c->d1);
        col[2 * i + 1] = fsa_plane_e_column(c, c->d2);
    }
}

/* Null vector of E from its signed 3x3 minors (the generalised cross
 * product of the three rows): v_j = (-1)^j det(E without column j), so
 * E v = 0 exactly in exact arithmetic. Two column cross products give all
 * four determinants. */
static void null_vector(const fsa_vec3 col[4], double v[4])
{
    fsa_vec3 x23 = fsa_v3_cross(col[2], col[3]), x01 = fsa_v3_cross(col[0], col[1]);
    v[0] = fsa_v3_dot(col[1], x23);
    v[1] = -fsa_v3_dot(col[0], x23);
    v[2] = fsa_v3_dot(x01, col[3]);
    v[3] = -fsa_v3_dot(x01, col[2]);
}

/* Relative volume test of docs/model.md §Half-planes: |v| > FSA_RANK_TOL |E_0||E_1||E_2|
 * over E's rows, compared squared. */
static int full_rank(const fsa_vec3 col[4], double vn2)
{
    double r0 = 0.0, r1 = 0.0, r2 = 0.0;
    int k;
    for (k = 0; k < 4; ++k) {
        r0 += col[k].x * col[k].x;
        r1 += col[k].y * col[k].y;
        r2 += col[k].z * col[k].z;
    }
    return vn2 > FSA_RANK_TOL * FSA_RANK_TOL * (r0 * r1 * r2) && isfinite(vn2);
}

/* |h| below this (rows and v are unit) counts as h = 0. */
#define H_ZERO_TOL 1e-12

static int h_sign(double h)
{
    return h > H_ZERO_TOL ? 1 : (h < -H_ZERO_TOL ? -1 : 0);
}

/* Rows normalised together (see hp_sink). */
#define SINK_BATCH 8

/* Where the half-planes go: stored (fsa_plane_halfplanes) or, when poly is
 * set, clipped into it at once (fsa_plane_clip: no array on the stack). */
typedef struct hp_sink {
    fsa_halfplane *hp;   /* storage of FSA_PLANE_MAX_HP, or NULL */
    int n_hp;
    fsa_polygon *poly;   /* polygon to clip, or NULL */
    double eps;          /* its on-line tolerance */
    int label;
    double force_scale;  /* m g0, N: a (0, 0, c) row with c below 1e-12 of it is rounding */
    int infeasible;      /* a row with (a, b) = 0 and c > 0 was seen */
    int full;            /* capacity: hp full, or the polygon would overflow */
    /* Rows waiting to be normalised, in emission order: a few at a time,
     * so that their square roots and divisions overlap (one after another
     * they are the critical path of the emission). */
    int n_wait;
    double wa[SINK_BATCH], wb[SINK_BATCH], wc[SINK_BATCH];
    const fsa_plane_bounds *bounds; /* interval box of V and Q, or NULL */
} hp_sink;

/* A row fsa_halfplane_make did not normalise: non-finite, overflowing or
 * with (a, b) = 0. A non-finite row (non-finite or overflowing geometry)
 * cannot be analysed: never vouch for it (a NaN row would pass a vertex
 * test, every comparison with NaN being false, and be dropped as
 * degenerate, c > scale being false for NaN). A degenerate one is the
 * constraint c <= 0, decided the same way for the stored half-planes and
 * the direct clip (fuzz_eval found a vertex test skipping a row
 * fsa_halfplane_make calls degenerate and infeasible, so the two
 * evaluations disagreed). */
static void emit_unnormalised(hp_sink *s, double a, double b, double c)
{
    if (!isfinite(a) || !isfinite(b) || !isfinite(c)) {
        s->infeasible = 1;
    } else {
        s->infeasible |= c > 1e-12 * s->force_scale;
    }
}

/* Take one normalised half-plane: clip it into the polygon, or store it.
 * Never silently drops a constraint: a full sink is reported. */
static void take_halfplane(hp_sink *s, const fsa_halfplane *h)
{
    if (s->poly != NULL) {
        /* The normalised half-plane, as stored ones are clipped: the same
         * arithmetic, so both evaluations make the same polygon (a raw
         * vertex test before it disagreed with the clip's on huge
         * coordinates). Most cut nothing (about 80 % in the governor):
         * the clip's own vertex test, inline, skips their call. */
        if (fsa_polygon_cuts(s->poly, h, s->eps) &&
            fsa_polygon_clip(s->poly, h, s->eps) != FSA_OK) {
            s->full = 1;
        }
    } else if (s->n_hp < FSA_PLANE_MAX_HP) {
        s->hp[s->n_hp++] = *h;
    } else {
        s->full = 1;
    }
}

/* Normalise the waiting rows and take each in order, or flag infeasibility
 * for one with no (a, b) part: fsa_halfplane_make, its square roots and
 * divisions first, all together. A row that normalises is finite (|(a, b)|
 * and c are), so the checks of emit_unnormalised are needed only for the
 * others. */
static void flush(hp_sink *s)
{
    double n[SINK_BATCH], inv[SINK_BATCH];
    int i;
    for (i = 0; i < s->n_wait; ++i) {
        n[i] = sqrt(s->wa[i] * s->wa[i] + s->wb[i] * s->wb[i]);
        inv[i] = 1.0 / n[i];
    }
    for (i = 0; i < s->n_wait; ++i) {
        fsa_halfplane h;
        if (fsa_halfplane_make_normed(s->wa[i], s->wb[i], s->wc[i], n[i], inv[i], s->label, &h) ==
            FSA_OK) {
            take_halfplane(s, &h);
        } else {
            emit_unnormalised(s, s->wa[i], s->wb[i], s->wc[i]);
        }
    }
    s->n_wait = 0;
}

/* Emit one row a sdd + b sd^2 + c <= 0 (in order; see flush). */
static inline void emit(hp_sink *s, double a, double b, double c)
{
    s->wa[s->n_wait] = a;
    s->wb[s->n_wait] = b;
    s->wc[s->n_wait] = c;
    if (++s->n_wait == SINK_BATCH) {
        flush(s);
    }
}

/* The reduction and emission twice (fsa/internal/planes_rows.h): with
 * the rows' weights a for a plane with an interval box, without them for
 * the exact route (and the build without boxes, FSA_PLANE_BOUNDS 0). */
#define PR(name) name##_exact
#define PR_WITH_A 0
#include "fsa/internal/planes_rows.h"
#undef PR
#undef PR_WITH_A
#if FSA_PLANE_BOUNDS
#define PR(name) name##_boxed
#define PR_WITH_A 1
#include "fsa/internal/planes_rows.h"
#undef PR
#undef PR_WITH_A
#endif

/* The plane's half-planes to s, by the route its box asks for. */
static fsa_status emit_halfplanes(const fsa_plane_problem *pp, hp_sink *s)
{
#if FSA_PLANE_BOUNDS
    if (s->bounds != NULL) {
        return emit_halfplanes_boxed(pp, s);
    }
#endif
    return emit_halfplanes_exact(pp, s);
}

/* A box this build cannot hold (FSA_PLANE_BOUNDS 0) and that is not
 * empty: refused, never ignored. */
static int bounds_refused(const fsa_plane_bounds *b)
{
#if FSA_PLANE_BOUNDS
    (void)b;
    return 0;
#else
    return b != NULL && (b->dv[0] != 0.0 || b->dv[1] != 0.0 || b->dv[2] != 0.0 ||
                         b->dq[0] != 0.0 || b->dq[1] != 0.0 || b->dq[2] != 0.0);
#endif
}

static void sink_init(hp_sink *s, int label, fsa_halfplane *hp, fsa_polygon *poly, double eps)
{
    s->hp = hp;
    s->n_hp = 0;
    s->poly = poly;
    s->eps = eps;
    s->label = label;
    s->force_scale = 0.0;
    s->infeasible = 0;
    s->full = 0;
    s->n_wait = 0;
    s->bounds = NULL;
}

fsa_status fsa_plane_halfplanes(const fsa_plane_problem *pp, int label, fsa_halfplane *hp,
                                int *n_hp, int *infeasible)
{
    return fsa_plane_halfplanes_bounded(pp, NULL, label, hp, n_hp, infeasible);
}

fsa_status fsa_plane_halfplanes_bounded(const fsa_plane_problem *pp, const fsa_plane_bounds *b,
                                        int label, fsa_halfplane *hp, int *n_hp, int *infeasible)
{
    hp_sink s;
    fsa_status st;
    if (pp == NULL || hp == NULL || n_hp == NULL || infeasible == NULL) {
        return FSA_E_ARG;
    }
    if (bounds_refused(b)) {
        *n_hp = 0;
        *infeasible = 1;
        return FSA_E_CAPACITY;
    }
    sink_init(&s, label, hp, NULL, 0.0);
    s.bounds = b;
    st = emit_halfplanes(pp, &s);
    *n_hp = st == FSA_E_DEGENERATE ? 0 : s.n_hp;
    *infeasible = s.infeasible;
    return st;
}

fsa_status fsa_plane_clip(const fsa_plane_problem *pp, int label, double eps, fsa_polygon *p)
{
    return fsa_plane_clip_bounded(pp, NULL, label, eps, p);
}

fsa_status fsa_plane_clip_bounded(const fsa_plane_problem *pp, const fsa_plane_bounds *b, int label,
                                  double eps, fsa_polygon *p)
{
    hp_sink s;
    fsa_status st;
    if (pp == NULL || p == NULL) {
        return FSA_E_ARG;
    }
    if (bounds_refused(b)) {
        p->n = 0;
        return FSA_E_CAPACITY;
    }
    sink_init(&s, label, NULL, p, eps);
    s.bounds = b;
    st = emit_halfplanes(pp, &s);
    if (st != FSA_OK || s.infeasible) {
        p->n = 0;
    }
    return st;
}

fsa_status fsa_plane_point_feasible(const fsa_plane_problem *pp, double sdd, double x,
                                    double tol_n, int *feasible)
{
    row_exact rows[MAX_ROWS];
    double lo = -INFINITY, hi = INFINITY;
    int n, j;
    if (pp == NULL || feasible == NULL) {
        return FSA_E_ARG;
    }
    n = reduce_rows_exact(pp, rows);
    if (n < 0) {
        return FSA_E_DEGENERATE;
    }
    for (j = 0; j < n; ++j) {
        double val = rows[j].alpha * sdd + rows[j].beta * x + rows[j].gamma;
        int s = h_sign(rows[j].h);
        if (s == 0 && val > tol_n) {
            *feasible = 0;
            return FSA_OK;
        }
        if (s > 0 && -(val - tol_n) / rows[j].h < hi) {
            hi = -(val - tol_n) / rows[j].h;
        }
        if (s < 0 && -(val - tol_n) / rows[j].h > lo) {
            lo = -(val - tol_n) / rows[j].h;
        }
    }
    *feasible = lo <= hi;
    return FSA_OK;
}
