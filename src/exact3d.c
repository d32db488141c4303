/* The exact 3-D FSA (see fsa/exact3d.h): the problem in the body frame,
 * the LP of its contact forces (friction pyramids by their edge rays), and
 * its projection onto (sdd, sd^2) by iterative projection (Bretl & Lall
 * 2008, section IV: inner and outer polygons, refine the edge with the
 * largest gap). */
#include "fsa/exact3d.h"
#include "fsa/internal/valid_vehicle.h"
#include "fsa/wheel.h"

#include <math.h>
#include <stddef.h>

#define PI 3.14159265358979323846
#define MIN_L 1e-6          /* |l_i| below this: the normal lies along body x */
#define PARALLEL 1e-12      /* cross product of unit normals counted as zero */
#define BOX_EPS 1e-9        /* a vertex this close to a box side is on it (relative) */
/* From this many vertices on, the widest edge is refined first (project):
 * rough-terrain FSAs have 10 to 17 vertices, and from 12 on the order
 * saves no more pivots there, while the rare FSA beyond the capacity ends
 * with a gap of 1e-2 (widest first throughout: 7e-3; counter-clockwise
 * throughout: 2.4e-2; tests/test_exact3d_brute, ordering_random). */
#define WIDEST_FROM 12

enum { U = 0, X = 1, LAMBDA0 = 2, ROWS = 6 };

fsa_x3_options fsa_x3_options_default(void)
{
    fsa_x3_options o;
    o.sides = 8;
    o.pyramid = FSA_X3_INSCRIBED;
    o.gyroscopic = 0;
    o.sdd_box_mps2 = FSA_SDD_BOX_DEFAULT;
    o.tol = 1e-6;
    o.max_lp = 4 + 2 * FSA_X3_MAX_VERTS;
    o.box = FSA_X3_BOX_RESERVE;
    return o;
}

static int finite3(fsa_vec3 p) { return isfinite(p.x) && isfinite(p.y) && isfinite(p.z); }

/* ---- The problem in the body frame ------------------------------------ */

fsa_status fsa_x3_build_valid(const fsa_vehicle *v, const fsa_path_point *pt, int n_contacts,
                              const fsa_vec3 *contact_w, const fsa_vec3 *normal_w,
                              fsa_x3_problem *out)
{
    const fsa_mat3 *R;
    int i;
    if (v == NULL || pt == NULL || contact_w == NULL || normal_w == NULL || out == NULL ||
        pt->status != FSA_OK || n_contacts < 1 ||
        n_contacts > FSA_X3_MAX_CONTACTS ||
        (n_contacts < FSA_WHEELS && v->load_reserve != 0.0)) { /* no static shares */
        return FSA_E_ARG;
    }
    R = &pt->pose.R;
    out->mass_kg = v->mass_kg;
    out->inertia_kgm2 = fsa_v3(v->ixx_kgm2, v->iyy_kgm2, v->izz_kgm2);
    out->mu_x = v->mu_x;
    out->mu_y = v->mu_y;
    out->v_max_mps = v->v_max_mps;
    out->t = fsa_m3_tmul_v(R, pt->t);
    out->k = fsa_m3_tmul_v(R, pt->k);
    out->g = fsa_m3_tmul_v(R, fsa_v3(0.0, 0.0, -FSA_G0));
    out->w_s = pt->w_s;
    out->w_ss = pt->w_ss;
    out->n_contacts = n_contacts;
    for (i = 0; i < n_contacts; ++i) {
        out->contact[i].r = fsa_m3_tmul_v(R, fsa_v3_sub(contact_w[i], pt->pose.c));
        out->contact[i].n = fsa_m3_tmul_v(R, normal_w[i]);
        /* The load reserve: each wheel's static share on level ground
         * (docs/model.md §Load reserve; vehicle.h), for the tricycle's
         * three contacts or the four wheels. */
        out->contact[i].reserve_n =
            n_contacts >= FSA_WHEELS
                ? fsa_vehicle_reserve_n(v, fsa_vehicle_static_share(v, n_contacts, i))
                : 0.0;
        if (!finite3(out->contact[i].r) || !finite3(out->contact[i].n)) {
            return FSA_E_ARG;
        }
    }
    return finite3(out->t) && finite3(out->k) && finite3(out->w_s) && finite3(out->w_ss)
               ? FSA_OK
               : FSA_E_ARG;
}

fsa_status fsa_x3_build(const fsa_vehicle *v, const fsa_path_point *pt, int n_contacts,
                        const fsa_vec3 *contact_w, const fsa_vec3 *normal_w, fsa_x3_problem *out)
{
    /* A caller's vehicle, validated at every call (the governor's once:
     * fsa/internal/valid_vehicle.h). */
    if (v == NULL || fsa_vehicle_validate(v) != FSA_OK) {
        return FSA_E_ARG;
    }
    return fsa_x3_build_valid(v, pt, n_contacts, contact_w, normal_w, out);
}

fsa_status fsa_x3_build_tricycle_valid(const fsa_vehicle *v, const fsa_path_point *pt,
                                       fsa_x3_problem *out)
{
    if (pt == NULL) {
        return FSA_E_ARG;
    }
    return fsa_x3_build_valid(v, pt, FSA_WHEELS, pt->pose.contact, pt->pose.normal, out);
}

fsa_status fsa_x3_build_tricycle(const fsa_vehicle *v, const fsa_path_point *pt,
                                 fsa_x3_problem *out)
{
    if (v == NULL || fsa_vehicle_validate(v) != FSA_OK) {
        return FSA_E_ARG;
    }
    return fsa_x3_build_tricycle_valid(v, pt, out);
}

/* A ball wheel of radius r centred at centre: its contact and normal on
 * the terrain's centre locus under the centre's ground track, or, without
 * a terrain, on the body's plane (centre - r e_z, as given). */
static fsa_status wheel4(const fsa_terrain *terrain, double r, fsa_vec3 centre, fsa_vec3 *contact,
                         fsa_vec3 *normal)
{
    fsa_wheel_contact wc;
    fsa_status st;
    if (terrain == NULL) {
        return FSA_OK;
    }
    st = fsa_wheel_locus(terrain, r, centre.x, centre.y, 0, &wc);
    if (st == FSA_OK) {
        *contact = wc.contact;
        *normal = wc.normal;
    }
    return st;
}

fsa_status fsa_x3_wheels4(const fsa_vehicle *v, const fsa_pose *pose, const fsa_terrain *terrain,
                          fsa_vec3 contact_w[FSA_X3_WHEELS4], fsa_vec3 normal_w[FSA_X3_WHEELS4])
{
    fsa_status st;
    int w;
    if (v == NULL || pose == NULL || contact_w == NULL || normal_w == NULL) {
        return FSA_E_ARG;
    }
    for (w = 0; w < FSA_X3_WHEELS4; ++w) {
        double a = v->cg_behind_front_m, b = v->wheelbase_m - a, half_t = 0.5 * v->track_m;
        double r = v->wheel_radius_m;
        fsa_vec3 body = fsa_v3(w < FSA_X3_RL ? a : -b, (w % 2) == 0 ? half_t : -half_t,
                               -v->cg_height_m);
        contact_w[w] = fsa_v3_add(pose->c, fsa_m3_mul_v(&pose->R, body));
        normal_w[w] = fsa_m3_col(&pose->R, 2);
        if (r > 0.0) {
            /* A ball wheel (fsa/wheel.h): its centre r above the body's
             * contact point, contact and normal from the centre locus, as
             * the pose's three (pose.h). */
            st = wheel4(terrain, r, fsa_v3_add(contact_w[w], fsa_v3_scale(normal_w[w], r)),
                        &contact_w[w], &normal_w[w]);
            if (st != FSA_OK) {
                return st;
            }
        } else if (terrain != NULL) {
            st = fsa_terrain_height(terrain, contact_w[w].x, contact_w[w].y,
                                    &contact_w[w].z, NULL, NULL);
            if (st == FSA_OK) {
                st = fsa_terrain_normal(terrain, contact_w[w].x, contact_w[w].y, &normal_w[w]);
            }
            if (st != FSA_OK) {
                return st;
            }
        }
    }
    return FSA_OK;
}

fsa_status fsa_x3_build_four_valid(const fsa_vehicle *v, const fsa_path_point *pt,
                                   const fsa_terrain *terrain, fsa_x3_problem *out)
{
    fsa_vec3 c[FSA_X3_WHEELS4], n[FSA_X3_WHEELS4];
    fsa_status st;
    if (pt == NULL) {
        return FSA_E_ARG;
    }
    st = fsa_x3_wheels4(v, &pt->pose, terrain, c, n);
    return st == FSA_OK ? fsa_x3_build_valid(v, pt, FSA_X3_WHEELS4, c, n, out) : st;
}

fsa_status fsa_x3_build_four(const fsa_vehicle *v, const fsa_path_point *pt,
                             const fsa_terrain *terrain, fsa_x3_problem *out)
{
    /* Validated before its wheels are placed: an invalid vehicle is
     * FSA_E_ARG whatever terrain its wheels would land on. */
    if (v == NULL || fsa_vehicle_validate(v) != FSA_OK) {
        return FSA_E_ARG;
    }
    return fsa_x3_build_four_valid(v, pt, terrain, out);
}

/* ---- The LP ------------------------------------------------------------ */

static int nonneg(double x) { return isfinite(x) && x >= 0.0; }

static int problem_ok(const fsa_x3_problem *p)
{
    int i;
    if (!(isfinite(p->mass_kg) && p->mass_kg > 0.0) || !finite3(p->inertia_kgm2) ||
        !nonneg(p->inertia_kgm2.x) || !nonneg(p->inertia_kgm2.y) || !nonneg(p->inertia_kgm2.z) ||
        !nonneg(p->mu_x) || !nonneg(p->mu_y) ||
        !(isfinite(p->v_max_mps) && p->v_max_mps > 0.0) || !finite3(p->t) || !finite3(p->k) ||
        !finite3(p->g) || !finite3(p->w_s) || !finite3(p->w_ss) || p->n_contacts < 1 ||
        p->n_contacts > FSA_X3_MAX_CONTACTS) {
        return 0;
    }
    for (i = 0; i < p->n_contacts; ++i) {
        if (!finite3(p->contact[i].r) || !finite3(p->contact[i].n) ||
            !nonneg(p->contact[i].reserve_n)) {
            return 0;
        }
    }
    return 1;
}

static int options_ok(const fsa_x3_options *o)
{
    return o->sides >= 3 && o->sides <= FSA_X3_MAX_SIDES &&
           (o->pyramid == FSA_X3_CIRCUMSCRIBED || o->pyramid == FSA_X3_INSCRIBED) &&
           isfinite(o->sdd_box_mps2) && o->sdd_box_mps2 > 0.0 && isfinite(o->tol) &&
           o->tol > 0.0 && o->max_lp >= 4 &&
           (o->box == FSA_X3_BOX_RESERVE || o->box == FSA_X3_BOX_CORNERS);
}

/* Column j of the six rows: force part f, moment part m. */
static void put_column(fsa_lp *lp, int j, fsa_vec3 f, fsa_vec3 m)
{
    lp->a[0][j] = f.x;
    lp->a[1][j] = f.y;
    lp->a[2][j] = f.z;
    lp->a[3][j] = m.x;
    lp->a[4][j] = m.y;
    lp->a[5][j] = m.z;
}

static fsa_vec3 times_inertia(const fsa_x3_problem *p, fsa_vec3 w)
{
    return fsa_v3(p->inertia_kgm2.x * w.x, p->inertia_kgm2.y * w.y, p->inertia_kgm2.z * w.z);
}

/* The u and x columns and the right-hand side: the motion terms of the
 * Newton-Euler equations moved to the left, divided by m. */
static void put_motion(const fsa_x3_problem *p, int gyroscopic, fsa_lp *lp)
{
    double inv_m = 1.0 / p->mass_kg;
    fsa_vec3 mx = times_inertia(p, p->w_ss);
    if (gyroscopic) { /* w x I w with w = W_s sd: (W_s x I W_s) x */
        mx = fsa_v3_add(mx, fsa_v3_cross(p->w_s, times_inertia(p, p->w_s)));
    }
    put_column(lp, U, fsa_v3_scale(p->t, -1.0), fsa_v3_scale(times_inertia(p, p->w_s), -inv_m));
    put_column(lp, X, fsa_v3_scale(p->k, -1.0), fsa_v3_scale(mx, -inv_m));
    lp->b[0] = -p->g.x;
    lp->b[1] = -p->g.y;
    lp->b[2] = -p->g.z;
    lp->b[3] = lp->b[4] = lp->b[5] = 0.0;
}

/* The load reserve (docs/model.md §Load reserve): f_i = R_i n_i + f_i'
 * with f_i' in the pyramid, so the contacts' columns supply the motion's
 * wrench less the reserve forces' wrench about the CG (per unit mass, as
 * the right-hand side): its first `rows` rows (3: the force rows only, for
 * a caller that rewrote them; ROWS: all). A contact without a reserve
 * leaves b as it is, bit for bit. */
static void put_load_reserve(const fsa_x3_problem *p, int rows, fsa_lp *lp)
{
    double inv_m = 1.0 / p->mass_kg;
    int i;
    for (i = 0; i < p->n_contacts; ++i) {
        fsa_vec3 f, m;
        if (p->contact[i].reserve_n == 0.0) {
            continue;
        }
        f = fsa_v3_scale(fsa_v3_unit(p->contact[i].n), p->contact[i].reserve_n * inv_m);
        m = fsa_v3_cross(p->contact[i].r, f);
        lp->b[0] -= f.x;
        lp->b[1] -= f.y;
        lp->b[2] -= f.z;
        if (rows == ROWS) {
            lp->b[3] -= m.x;
            lp->b[4] -= m.y;
            lp->b[5] -= m.z;
        }
    }
}

/* The edge rays of contact i's pyramid (exact3d.h): sides columns. */
static fsa_status put_contact(const fsa_x3_problem *p, const fsa_x3_options *o, int i,
                              fsa_lp *lp)
{
    fsa_vec3 n = fsa_v3_unit(p->contact[i].n), l, w, r = p->contact[i].r;
    double half = PI / o->sides, rho = 1.0, c, s, cs = cos(2.0 * half), sn = sin(2.0 * half);
    int k;
    l = fsa_v3_sub(fsa_v3(1.0, 0.0, 0.0), fsa_v3_scale(n, n.x));
    if (fsa_v3_norm(n) == 0.0 || fsa_v3_norm(l) < MIN_L) {
        return FSA_E_DEGENERATE;
    }
    l = fsa_v3_unit(l);
    w = fsa_v3_cross(n, l);
    c = 1.0;
    s = 0.0;
    if (o->pyramid == FSA_X3_CIRCUMSCRIBED) { /* vertices between the faces */
        rho = 1.0 / cos(half);
        c = cos(half);
        s = sin(half);
    }
    for (k = 0; k < o->sides; ++k) {
        fsa_vec3 g = fsa_v3_add(n, fsa_v3_add(fsa_v3_scale(l, rho * p->mu_x * c),
                                              fsa_v3_scale(w, rho * p->mu_y * s)));
        double c2 = c * cs - s * sn;
        put_column(lp, LAMBDA0 + i * o->sides + k, g, fsa_v3_cross(r, g));
        s = s * cs + c * sn; /* rotate (c, s) by 2 pi / sides */
        c = c2;
    }
    return FSA_OK;
}

fsa_status fsa_x3_lp_setup(const fsa_x3_problem *p, const fsa_x3_options *opt, fsa_lp *lp)
{
    int i, n;
    if (p == NULL || opt == NULL || lp == NULL || !problem_ok(p) || !options_ok(opt)) {
        return FSA_E_ARG;
    }
    n = LAMBDA0 + p->n_contacts * opt->sides;
    if (fsa_lp_setup(lp, n, ROWS, 0) != FSA_OK) {
        return FSA_E_CAPACITY;
    }
    put_motion(p, opt->gyroscopic, lp);
    put_load_reserve(p, ROWS, lp);
    for (i = 0; i < p->n_contacts; ++i) {
        fsa_status st = put_contact(p, opt, i, lp);
        if (st != FSA_OK) {
            return st;
        }
    }
    lp->lo[U] = -opt->sdd_box_mps2;
    lp->hi[U] = opt->sdd_box_mps2;
    lp->lo[X] = 0.0;
    lp->hi[X] = p->v_max_mps * p->v_max_mps;
    return FSA_OK;
}

/* ---- Iterative projection ---------------------------------------------- */

/* A support point with the arc of directions its LP basis is optimal
 * for (fsa_lp_objective_arc): every direction on it is supported there. */
typedef struct support_pt {
    fsa_vec2 p, cw, ccw;
} support_pt;

/* The support point in direction d: the first LP solves from scratch,
 * later ones start from the previous basis. What the LP found; a refused
 * call (the problem's data were checked by fsa_x3_lp_setup, so none is
 * expected) counts as ITER_LIMIT: no support point, no convergence. */
static fsa_lp_result support(fsa_x3_work *w, fsa_vec2 d, int first, fsa_x3_result *out,
                             support_pt *sp)
{
    double d0[2];
    fsa_lp_result st = FSA_LP_ITER_LIMIT;
    fsa_status called;
    w->lp.c[U] = d0[0] = d.a;
    w->lp.c[X] = d0[1] = d.b;
    called = first ? fsa_lp_solve(&w->lp, &st) : fsa_lp_reoptimize(&w->lp, NULL, &st);
    ++out->n_lp;
    out->pivots += w->lp.iterations;
    if (called != FSA_OK) {
        return FSA_LP_ITER_LIMIT;
    }
    if (st == FSA_LP_OPTIMAL) {
        double cw[2], ccw[2];
        if (fsa_lp_objective_arc(&w->lp, U, X, d0, cw, ccw) != FSA_OK) {
            /* Not expected (the LP was just solved, its columns are the
             * problem's): an arc of d alone, the one direction known to be
             * supported there (and no arc read uninitialised, which the
             * link-time optimised build's inlining lets GCC see). */
            cw[0] = ccw[0] = d0[0];
            cw[1] = ccw[1] = d0[1];
        }
        sp->p = (fsa_vec2){w->lp.z[U], w->lp.z[X]};
        sp->cw = (fsa_vec2){cw[0], cw[1]};
        sp->ccw = (fsa_vec2){ccw[0], ccw[1]};
    }
    return st;
}

/* Insert support point sp as vertex at. */
static void insert_vertex(fsa_x3_work *w, int at, const support_pt *sp)
{
    int i;
    for (i = w->n; i > at; --i) {
        w->u[i] = w->u[i - 1];
        w->x[i] = w->x[i - 1];
        w->n_lo[i] = w->n_lo[i - 1];
        w->n_hi[i] = w->n_hi[i - 1];
        w->done[i] = w->done[i - 1];
    }
    w->u[at] = sp->p.a;
    w->x[at] = sp->p.b;
    w->n_lo[at] = sp->cw;
    w->n_hi[at] = sp->ccw;
    w->done[at] = 0;
    if (at > 0) {
        w->done[at - 1] = 0;
    }
    ++w->n;
}

/* Counter-clockwise angle from a to b, in [0, 2 pi). */
static double ccw_angle(fsa_vec2 a, fsa_vec2 b)
{
    double t = atan2(fsa_v2_cross(a, b), fsa_v2_dot(a, b));
    return t < 0.0 ? t + 2.0 * PI : t;
}

/* Is d on the arc of vertex i (from n_lo to n_hi, counter-clockwise)? */
static int on_arc(const fsa_x3_work *w, int i, fsa_vec2 d)
{
    return ccw_angle(w->n_lo[i], d) <= ccw_angle(w->n_lo[i], w->n_hi[i]) + 1e-12;
}

/* Append the support point of the next initial direction, merging it
 * with the last vertex when they coincide (a corner supports a range of
 * directions: the arcs join). */
static void append_initial(fsa_x3_work *w, const support_pt *sp, double tol)
{
    int last = w->n - 1;
    if (w->n > 0 && fabs(sp->p.a - w->u[last]) <= tol && fabs(sp->p.b - w->x[last]) <= tol) {
        w->n_hi[last] = sp->ccw;
        return;
    }
    insert_vertex(w, w->n, sp);
}

/* The four axis directions, counter-clockwise, each skipped when the last
 * vertex's arc already covers it; the first LP is phase 1 too, and its
 * infeasibility is the empty FSA. */
static fsa_status initial_polygon(fsa_x3_work *w, const fsa_x3_options *o, fsa_x3_result *out)
{
    static const fsa_vec2 dir[4] = {{1.0, 0.0}, {0.0, 1.0}, {-1.0, 0.0}, {0.0, -1.0}};
    int k;
    w->n = 0;
    for (k = 0; k < 4; ++k) {
        support_pt sp;
        fsa_vec2 d = dir[k];
        fsa_lp_result st;
        if (w->n > 0 && (on_arc(w, w->n - 1, d) || on_arc(w, 0, d))) {
            continue;
        }
        st = support(w, d, k == 0, out, &sp);
        if (st == FSA_LP_INFEASIBLE) {
            return FSA_OK; /* empty: w->n = 0 */
        }
        if (st != FSA_LP_OPTIMAL) {
            return FSA_E_NO_CONVERGENCE; /* keeps the vertices found so far */
        }
        append_initial(w, &sp, o->tol);
    }
    if (w->n > 1 && fabs(w->u[0] - w->u[w->n - 1]) <= o->tol &&
        fabs(w->x[0] - w->x[w->n - 1]) <= o->tol) {
        w->n_lo[0] = w->n_lo[w->n - 1];
        --w->n;
    }
    return FSA_OK;
}

/* Gap of edge i (vertex i to i+1): how far beyond the edge the outer
 * polygon reaches, i.e. the distance from the edge to the intersection of
 * the supporting lines at its ends; *e: the edge's outward unit normal. */
static double edge_gap(const fsa_x3_work *w, int i, fsa_vec2 *e)
{
    int j = (i + 1) % w->n;
    fsa_vec2 n1 = w->n_hi[i], n2 = w->n_lo[j], edge = {w->u[j] - w->u[i], w->x[j] - w->x[i]};
    double len = fsa_v2_norm(edge), den = fsa_v2_cross(n1, n2), h1, h2, qa, qb, gap;
    if (!(len > 0.0)) {
        *e = n1;
        return 0.0;
    }
    *e = (fsa_vec2){edge.b / len, -edge.a / len};
    if (w->done[i]) {
        return 0.0;
    }
    if (den <= PARALLEL) { /* supporting lines parallel: one line, or open outward */
        return fsa_v2_dot(n1, n2) > 0.0 ? 0.0 : INFINITY;
    }
    h1 = n1.a * w->u[i] + n1.b * w->x[i];
    h2 = n2.a * w->u[j] + n2.b * w->x[j];
    qa = (h1 * n2.b - n1.b * h2) / den;
    qb = (n1.a * h2 - n2.a * h1) / den;
    gap = e->a * (qa - w->u[i]) + e->b * (qb - w->x[i]);
    return gap > 0.0 ? gap : 0.0;
}

/* The edge with the largest gap (its index, *gap and *e). */
static int widest_edge(const fsa_x3_work *w, double *gap, fsa_vec2 *e)
{
    int i, best = -1;
    *gap = 0.0;
    for (i = 0; i < w->n && w->n > 1; ++i) {
        fsa_vec2 ei;
        double g = edge_gap(w, i, &ei);
        if (best < 0 || g > *gap) {
            best = i;
            *gap = g;
            *e = ei;
        }
    }
    return best;
}

/* One refinement of edge i: the support point in its outward normal e is
 * either on the edge (it is an edge of the FSA) or a new vertex. */
static fsa_status refine(fsa_x3_work *w, int i, fsa_vec2 e, const fsa_x3_options *o,
                         fsa_x3_result *out)
{
    int j = (i + 1) % w->n;
    support_pt sp;
    if (support(w, e, 0, out, &sp) != FSA_LP_OPTIMAL) {
        return FSA_E_NO_CONVERGENCE;
    }
    if (e.a * (sp.p.a - w->u[i]) + e.b * (sp.p.b - w->x[i]) <= o->tol) {
        w->n_hi[i] = e;
        w->n_lo[j] = e;
        w->done[i] = 1;
        return FSA_OK;
    }
    if (w->n >= FSA_X3_MAX_VERTS) {
        return FSA_E_CAPACITY;
    }
    insert_vertex(w, i + 1, &sp);
    return FSA_OK;
}

/* The first edge from cur on, counter-clockwise, whose gap exceeds tol
 * (its index and outward normal *e), or -1: every gap is within tol. */
static int next_edge(const fsa_x3_work *w, int cur, double tol, fsa_vec2 *e)
{
    int k;
    for (k = 0; k < w->n && w->n > 1; ++k) {
        int i = (cur + k) % w->n;
        if (edge_gap(w, i, e) > tol) {
            return i;
        }
    }
    return -1;
}

/* Refine until every gap is within tol (converged), or the LP budget or
 * the vertex capacity stops it: the inner polygon is then still inside the
 * FSA, within out->gap of it (not an error). An LP that fails is one.
 * Order: counter-clockwise round the polygon, an edge at a time (a new
 * vertex's first edge next), not Bretl & Lall's widest edge first: each LP
 * then starts from the basis of the vertex it ended at, an end of the edge
 * it refines, a pivot or two from the answer (30 % fewer pivots on rough
 * terrain, the same polygon). From WIDEST_FROM vertices on, the widest
 * edge first (Bretl & Lall): an FSA of more vertices than the capacity
 * then ends with its largest gaps closed, not its first edges. */
static fsa_status project(fsa_x3_work *w, const fsa_x3_options *o, fsa_x3_result *out)
{
    fsa_status st = initial_polygon(w, o, out);
    int cur = 0;
    while (st == FSA_OK) {
        fsa_vec2 e = {0.0, 0.0};
        int i = w->n < WIDEST_FROM ? next_edge(w, cur, o->tol, &e) : widest_edge(w, &out->gap, &e),
            n_before = w->n;
        if (i < 0 || (w->n >= WIDEST_FROM && out->gap <= o->tol)) {
            (void)widest_edge(w, &out->gap, &e); /* <= tol */
            out->converged = 1;
            return FSA_OK;
        }
        if (out->n_lp >= o->max_lp) {
            break;
        }
        st = refine(w, i, e, o, out);
        cur = w->n > n_before ? i : i + 1; /* a new vertex: its first edge */
    }
    if (w->n > 0) { /* stopped early: what is left to find */
        fsa_vec2 e;
        (void)widest_edge(w, &out->gap, &e);
    }
    return st == FSA_E_CAPACITY ? FSA_OK : st;
}

/* Which box side, if any, a vertex lies on: bit mask. */
static int box_sides(double u, double x, double box, double x_max)
{
    double eu = BOX_EPS * box, ex = BOX_EPS * (x_max > 1.0 ? x_max : 1.0);
    return (u >= box - eu ? 1 : 0) | (u <= -box + eu ? 2 : 0) | (x <= ex ? 4 : 0) |
           (x >= x_max - ex ? 8 : 0);
}

/* Does vertex i lie on the segment between its neighbours (within tol)?
 * Such a vertex (an LP's answer in the middle of an edge) adds nothing. */
static int between_neighbours(const fsa_x3_work *w, int i, double tol)
{
    int p = (i + w->n - 1) % w->n, q = (i + 1) % w->n;
    fsa_vec2 chord = {w->u[q] - w->u[p], w->x[q] - w->x[p]};
    fsa_vec2 off = {w->u[i] - w->u[p], w->x[i] - w->x[p]};
    double len2 = fsa_v2_dot(chord, chord), along = fsa_v2_dot(off, chord);
    return w->n > 2 && len2 > 0.0 && along > 0.0 && along < len2 &&
           fabs(fsa_v2_cross(chord, off)) <= tol * sqrt(len2);
}

/* Label poly's edges: FSA_LABEL_BOX where both ends lie on one box side,
 * FSA_X3_LABEL elsewhere. */
static void label_edges(const fsa_x3_problem *p, const fsa_x3_options *o, fsa_polygon *poly)
{
    double x_max = p->v_max_mps * p->v_max_mps;
    int i, n = poly->n;
    for (i = 0; i < n; ++i) {
        int j = (i + 1) % n;
        int common = box_sides(poly->u[i], poly->x[i], o->sdd_box_mps2, x_max) &
                     box_sides(poly->u[j], poly->x[j], o->sdd_box_mps2, x_max);
        poly->label[i] = common != 0 && n > 1 ? FSA_LABEL_BOX : FSA_X3_LABEL;
    }
}

/* The inner polygon as an fsa_polygon: box edges labelled FSA_LABEL_BOX,
 * the others FSA_X3_LABEL. */
static void output_polygon(const fsa_x3_work *w, const fsa_x3_problem *p,
                           const fsa_x3_options *o, fsa_polygon *poly)
{
    int i, n = 0;
    for (i = 0; i < w->n; ++i) {
        if (!between_neighbours(w, i, o->tol)) {
            poly->u[n] = w->u[i];
            poly->x[n] = w->x[i];
            ++n;
        }
    }
    poly->n = n;
    label_edges(p, o, poly);
}

/* out's counters and polygon cleared. */
static void result_clear(fsa_x3_result *out)
{
    out->poly.n = 0;
    out->gap = 0.0;
    out->converged = 0;
    out->n_lp = 0;
    out->pivots = 0;
}

fsa_status fsa_x3_eval(const fsa_x3_problem *p, const fsa_x3_options *opt, fsa_x3_work *w,
                       fsa_x3_result *out)
{
    fsa_x3_options o = opt != NULL ? *opt : fsa_x3_options_default();
    if (out == NULL) {
        return FSA_E_ARG;
    }
    result_clear(out);
    out->status = w == NULL ? FSA_E_ARG : fsa_x3_lp_setup(p, &o, &w->lp);
    if (out->status == FSA_OK) {
        out->status = project(w, &o, out);
        output_polygon(w, p, &o, &out->poly);
    }
    out->m = fsa_margins_of(&out->poly, o.sdd_box_mps2, 1);
    return out->status;
}

/* ---- An interval box on the geometry (docs/model.md §Exact3D, "Map
 * uncertainty") ---------------------------------------------------------- */

/* On-line tolerance of the corner clips (fsa.c's CLIP_EPS: normalised
 * half-plane units, m/s^2 along the normal). */
#define BOX_CLIP_EPS 1e-9

static int box_ok(const fsa_geom_bounds *b)
{
    return nonneg(b->k_m1) && nonneg(b->k_course_m1) && nonneg(b->tilt_rad) && nonneg(b->w_ss[0]) && nonneg(b->w_ss[1]) &&
           nonneg(b->w_ss[2]);
}

/* The interval hull [lo, hi] of component gi of every vector at an angle
 * <= tilt (0 .. pi) from g (|g| = g0): the angle alpha between g and the
 * component's axis moves by at most tilt, so the component lies in
 * [g0 cos(min(pi, alpha + tilt)), g0 cos(max(0, alpha - tilt))], both
 * ends reached on the great circle through g and the axis. */
static void tilt_interval(double gi, double g0, double tilt, double *lo, double *hi)
{
    double c = g0 > 0.0 ? gi / g0 : 0.0, s, ct = cos(tilt), st = sin(tilt);
    if (!(tilt > 0.0)) {
        *lo = *hi = gi;
        return;
    }
    c = c > 1.0 ? 1.0 : c < -1.0 ? -1.0 : c;
    s = sqrt(1.0 - c * c);
    *hi = c >= ct ? g0 : g0 * (c * ct + s * st);
    *lo = c <= -ct ? -g0 : g0 * (c * ct - s * st);
}

/* Half-width of row i's required force over the box at sd^2 = x:
 * alpha_i x + beta_i, and the middle of its right-hand side, for the
 * reserve LP. Force rows: k_i +- dk (alpha = dk, plus the course
 * tolerance's share along body axis i, fsa_geom_k_half), gravity over its tilt
 * interval (beta and the middle from tilt_interval); moment rows: W_ss_i
 * +- its half-width (alpha = I_i dW_i / m), no beta. */
static void row_interval(const fsa_x3_problem *p, const fsa_geom_bounds *b, int i, double *alpha,
                         double *beta, double *mid)
{
    double gc[3] = {p->g.x, p->g.y, p->g.z};
    double in[3] = {p->inertia_kgm2.x, p->inertia_kgm2.y, p->inertia_kgm2.z};
    if (i < 3) {
        double lo, hi, tilt = b->tilt_rad < PI ? b->tilt_rad : PI;
        fsa_vec3 e = {0.0, 0.0, 0.0};
        e.x = i == 0 ? 1.0 : 0.0;
        e.y = i == 1 ? 1.0 : 0.0;
        e.z = i == 2 ? 1.0 : 0.0;
        tilt_interval(gc[i], fsa_v3_norm(p->g), tilt, &lo, &hi);
        *alpha = fsa_geom_k_half(b, e, p->t, p->g); /* p->g: the vertical, body frame */
        *beta = 0.5 * (hi - lo);
        *mid = -0.5 * (hi + lo); /* b_i = -g_i */
    } else {
        *alpha = in[i - 3] * b->w_ss[i - 3] / p->mass_kg;
        *beta = 0.0;
        *mid = 0.0;
    }
}

/* Corner `corner` of the box written into the LP fsa_x3_lp_setup made of
 * p (put_motion: force row i reads ... - k_i x + sum G lambda = -g_i,
 * moment row 3+i ... - (I W_ss)_i x / m + ... = 0), each row's ends from
 * its interval (row_interval: middle +- half-width). Bit i set: force row
 * i's required force -g_i' + k_i' x at the top of its interval, i.e.
 * k_i' = k_i + dk and g_i' at the bottom of its tilt interval (x >= 0, so
 * the two ends go together); clear: k_i - dk and the top. Bit 3+i: W_ss_i
 * + or - its half-width (the moment rows' right-hand side stays 0). */
static void put_corner(const fsa_x3_problem *p, const fsa_geom_bounds *b, int corner, fsa_lp *lp)
{
    int i;
    for (i = 0; i < ROWS; ++i) {
        double alpha, beta, mid, sgn = (corner >> i) & 1 ? 1.0 : -1.0;
        row_interval(p, b, i, &alpha, &beta, &mid);
        lp->a[i][X] -= sgn * alpha;
        if (i < 3) {
            lp->b[i] = mid + sgn * beta;
        }
    }
    put_load_reserve(p, 3, lp); /* the force rows were rewritten */
}

/* Bit mask of the rows whose interval is not a point: a corner's bit
 * there matters; elsewhere it is held at 0 (the corner loop skips it). */
static int box_rows(const fsa_geom_bounds *b, fsa_vec3 inertia)
{
    double in[3] = {inertia.x, inertia.y, inertia.z};
    int i, rows = b->k_m1 > 0.0 || b->tilt_rad > 0.0 || b->k_course_m1 > 0.0 ? 7 : 0;
    for (i = 0; i < 3; ++i) {
        rows |= in[i] * b->w_ss[i] > 0.0 ? 1 << (3 + i) : 0;
    }
    return rows;
}

/* Clip poly by h; where the clip would pass the vertex capacity, first
 * drop the vertex whose removal loses least area (fsa_polygon_reduce: an
 * inner approximation, so still conservative; *exact = 0). */
static fsa_status clip_inner(fsa_polygon *poly, const fsa_halfplane *h, int *exact)
{
    fsa_status st = fsa_polygon_clip(poly, h, BOX_CLIP_EPS);
    if (st == FSA_E_CAPACITY) {
        fsa_polygon_reduce(poly, FSA_POLY_MAX_VERTS - 1);
        *exact = 0;
        st = fsa_polygon_clip(poly, h, BOX_CLIP_EPS);
    }
    return st;
}

/* Clip poly by every edge of the work's inner polygon (counter-clockwise):
 * the half-planes n.(z - z_i) <= 0, n the edge's outward normal. A corner
 * FSA of fewer than three vertices has no area: poly empties (a segment
 * the clips could not hold is never vouched for). */
static fsa_status clip_by_inner(const fsa_x3_work *w, fsa_polygon *poly, int *exact)
{
    int i;
    if (w->n < 3) {
        poly->n = 0;
        return FSA_OK;
    }
    for (i = 0; i < w->n && poly->n > 0; ++i) {
        int j = (i + 1) % w->n;
        double a = w->x[j] - w->x[i], b = w->u[i] - w->u[j];
        fsa_halfplane h;
        if (fsa_halfplane_make(a, b, -(a * w->u[i] + b * w->x[i]), FSA_X3_LABEL, &h) == FSA_OK &&
            fsa_polygon_cuts(poly, &h, BOX_CLIP_EPS)) {
            fsa_status st = clip_inner(poly, &h, exact);
            if (st != FSA_OK) {
                return st;
            }
        }
    }
    return FSA_OK;
}

/* One corner's FSA (in w), clipped into out->poly; its LPs, pivots, gap
 * and convergence added to out's (the LP budget max_lp is per corner). */
static fsa_status eval_corner(const fsa_x3_problem *p, const fsa_geom_bounds *b, int corner,
                              const fsa_x3_options *o, fsa_x3_work *w, fsa_x3_result *out)
{
    int n_lp = out->n_lp, pivots = out->pivots, conv = out->converged;
    double gap = out->gap;
    fsa_status st = fsa_x3_lp_setup(p, o, &w->lp);
    if (st != FSA_OK) {
        return st;
    }
    put_corner(p, b, corner, &w->lp);
    out->n_lp = out->pivots = out->converged = 0;
    out->gap = 0.0;
    st = project(w, o, out);
    out->n_lp += n_lp;
    out->pivots += pivots;
    out->converged &= conv;
    out->gap = gap > out->gap ? gap : out->gap;
    return st == FSA_OK ? clip_by_inner(w, &out->poly, &out->converged) : st;
}

/* Cholesky factor of the 6 x 6 m in place (lower triangle); 0 when m is
 * not positive definite well enough (rank of the contact forces < 6). */
static int cholesky6(double m[ROWS][ROWS])
{
    int i, j, k;
    double scale = 0.0;
    for (i = 0; i < ROWS; ++i) {
        scale = m[i][i] > scale ? m[i][i] : scale;
    }
    for (j = 0; j < ROWS; ++j) {
        double d = m[j][j];
        for (k = 0; k < j; ++k) {
            d -= m[j][k] * m[j][k];
        }
        if (!(d > 1e-12 * scale)) {
            return 0;
        }
        m[j][j] = sqrt(d);
        for (i = j + 1; i < ROWS; ++i) {
            double v = m[i][j];
            for (k = 0; k < j; ++k) {
                v -= m[i][k] * m[j][k];
            }
            m[i][j] = v / m[j][j];
        }
    }
    return 1;
}

/* y = m^-1 e_r from the Cholesky factor. */
static void cholesky6_unit(double m[ROWS][ROWS], int r, double y[ROWS])
{
    int i, k;
    for (i = 0; i < ROWS; ++i) {
        double v = i == r ? 1.0 : 0.0;
        for (k = 0; k < i; ++k) {
            v -= m[i][k] * y[k];
        }
        y[i] = v / m[i][i];
    }
    for (i = ROWS - 1; i >= 0; --i) {
        double v = y[i];
        for (k = i + 1; k < ROWS; ++k) {
            v -= m[k][i] * y[k];
        }
        y[i] = v / m[i][i];
    }
}

/* The reserve LP (docs/model.md §Exact3D "Map uncertainty"): row i's
 * required force varies over the box by e_i, |e_i| <= alpha_i x + beta_i,
 * about its middle. The contacts answer e_i with the fixed weights nu_i =
 * G^T (G G^T)^-1 e_i (G the edge rays' columns: the least-norm forces
 * making a unit force on row i), so lambda = mu + sum_i (alpha_i x +
 * beta_i) |nu_i| + sum_i e_i nu_i >= 0 for every e when mu >= 0, and
 * G lambda = G mu + sum_i (alpha_i x + beta_i) G |nu_i| + e. The LP in
 * (u, x, mu) is the nominal one with x's column + sum alpha_i G|nu_i| and
 * the right-hand side middle - sum beta_i G|nu_i|: every (u, x) it allows
 * holds for the whole box. 0 when G G^T is singular (mu = 0, say): the
 * caller takes the corners. */
static int put_reserve(const fsa_x3_problem *p, const fsa_geom_bounds *b, fsa_lp *lp)
{
    double m[ROWS][ROWS], y[ROWS];
    int i, r, j, n = lp->n;
    for (i = 0; i < ROWS; ++i) {
        for (r = 0; r <= i; ++r) {
            double v = 0.0;
            for (j = LAMBDA0; j < n; ++j) {
                v += lp->a[i][j] * lp->a[r][j];
            }
            m[i][r] = m[r][i] = v;
        }
    }
    if (!cholesky6(m)) {
        return 0;
    }
    for (r = 0; r < 3; ++r) { /* the force rows' middles first */
        double alpha, beta;
        row_interval(p, b, r, &alpha, &beta, &lp->b[r]);
    }
    put_load_reserve(p, 3, lp); /* ... less the load reserve's forces */
    for (r = 0; r < ROWS; ++r) {
        double alpha, beta, mid, q[ROWS] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
        row_interval(p, b, r, &alpha, &beta, &mid);
        if (!(alpha > 0.0 || beta > 0.0)) {
            continue;
        }
        cholesky6_unit(m, r, y);
        for (j = LAMBDA0; j < n; ++j) { /* q = G |nu_r|, nu_r,j = G_j . y */
            double nu = 0.0;
            for (i = 0; i < ROWS; ++i) {
                nu += lp->a[i][j] * y[i];
            }
            for (i = 0; i < ROWS; ++i) {
                q[i] += fabs(nu) * lp->a[i][j];
            }
        }
        for (i = 0; i < ROWS; ++i) {
            lp->a[i][X] += alpha * q[i];
            lp->b[i] -= beta * q[i];
        }
    }
    return 1;
}

/* The reserve method: one projection. *singular: G G^T was singular
 * (nothing done). */
static fsa_status eval_reserve(const fsa_x3_problem *p, const fsa_geom_bounds *b,
                               const fsa_x3_options *o, fsa_x3_work *w, fsa_x3_result *out,
                               int *singular)
{
    fsa_status st = fsa_x3_lp_setup(p, o, &w->lp);
    *singular = 0;
    if (st != FSA_OK) {
        return st;
    }
    if (!put_reserve(p, b, &w->lp)) {
        *singular = 1;
        return FSA_OK;
    }
    st = project(w, o, out);
    if (st == FSA_OK) {
        output_polygon(w, p, o, &out->poly);
    }
    return st;
}

/* The corners' method: out->poly (the box polygon) clipped by every
 * corner's FSA, 2^r of them at most (r active rows), until one empties it. */
static fsa_status eval_corners(const fsa_x3_problem *p, const fsa_geom_bounds *b,
                               const fsa_x3_options *o, fsa_x3_work *w, fsa_x3_result *out)
{
    fsa_status st = FSA_OK;
    int rows = box_rows(b, p->inertia_kgm2), corner;
    out->converged = 1;
    for (corner = 0; st == FSA_OK && out->poly.n > 0 && corner <= rows; ++corner) {
        if ((corner & ~rows) == 0) {
            st = eval_corner(p, b, corner, o, w, out);
        }
    }
    label_edges(p, o, &out->poly);
    return st;
}

fsa_status fsa_x3_eval_boxed(const fsa_x3_problem *p, const fsa_geom_bounds *b,
                             const fsa_x3_options *opt, fsa_x3_work *w, fsa_x3_result *out)
{
    fsa_x3_options o = opt != NULL ? *opt : fsa_x3_options_default();
    int singular = 1;
    if (fsa_geom_bounds_empty(b)) {
        return fsa_x3_eval(p, opt, w, out);
    }
    if (out == NULL) {
        return FSA_E_ARG;
    }
    result_clear(out);
    out->status = FSA_E_ARG;
    if (w != NULL && p != NULL && problem_ok(p) && options_ok(&o) && box_ok(b)) {
        out->status = fsa_polygon_box(&out->poly, -o.sdd_box_mps2, o.sdd_box_mps2, 0.0,
                                      p->v_max_mps * p->v_max_mps);
    }
    if (out->status == FSA_OK && o.box == FSA_X3_BOX_RESERVE) {
        out->status = eval_reserve(p, b, &o, w, out, &singular);
        if (singular) { /* G G^T singular: the corners, counted afresh */
            out->n_lp = out->pivots = 0;
        }
    }
    if (out->status == FSA_OK && singular) {
        out->status = eval_corners(p, b, &o, w, out);
    }
    if (out->status != FSA_OK) {
        out->poly.n = 0;
        out->converged = 0;
    }
    out->m = fsa_margins_of(&out->poly, o.sdd_box_mps2, 1);
    return out->status;
}
