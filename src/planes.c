/* The three planar projections and the exact reduction of contact-force
 * limits to half-planes in (sdd, sd^2) (see fsa/planes.h; MODEL.md
 * "Planar projections" and "From forces to half-planes"). */
#include "fsa/planes.h"

#include <math.h>
#include <stddef.h>

/* Friction rows of one plane: at most 4 per contact (box). */
#define MAX_ROWS 8

/* One friction row A phi <= b reduced to
 * alpha sdd + beta sd^2 + gamma + lambda h <= 0 (MODEL.md). */
typedef struct row {
    double alpha, beta, gamma, h;
} row;

const char *fsa_plane_name(fsa_plane_id id)
{
    switch (id) {
    case FSA_PLANE_PITCH: return "pitch";
    case FSA_PLANE_ROLL: return "roll";
    case FSA_PLANE_YAW: return "yaw";
    default: return "none";
    }
}

/* ---- Projection onto a plane (MODEL.md table) ------------------------- */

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
    *out = v2(p.a / len, p.b / len);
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

/* A box contact with rolling direction at angle beta from e_a. */
static void box_contact(const frame2 *f, fsa_vec3 c, fsa_vec3 p, double beta,
                        const fsa_vehicle *v, double load_n, fsa_plane_contact *out)
{
    out->r = project(f, fsa_v3_sub(p, c));
    out->d1 = v2(cos(beta), sin(beta));
    out->d2 = v2(-sin(beta), cos(beta));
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
    fsa_vec3 rear = fsa_v3_scale(fsa_v3_add(ps->contact[FSA_WHEEL_RL], ps->contact[FSA_WHEEL_RR]), 0.5);
    fsa_vec3 rear_n = fsa_v3_unit(fsa_v3_add(ps->normal[FSA_WHEEL_RL], ps->normal[FSA_WHEEL_RR]));
    fsa_plane_contact *c0 = &out->contact[0], *c1 = &out->contact[1];
    if (id == FSA_PLANE_YAW) {
        /* Normal load m g_k / 2 per wheel, g_k = -g . e_z (paper eq. 21);
         * the front wheel steered by the kinematic bicycle's beta. */
        double g_k = FSA_G0 * ps->R.m[2][2];
        double beta = atan(v->wheelbase_m * w_s_z);
        box_contact(f, ps->c, ps->contact[FSA_WHEEL_F], beta, v, 0.5 * v->mass_kg * g_k, c0);
        box_contact(f, ps->c, rear, 0.0, v, 0.5 * v->mass_kg * g_k, c1);
        out->friction = FSA_FRICTION_BOX;
        return FSA_OK;
    }
    out->friction = FSA_FRICTION_CONE;
    if (id == FSA_PLANE_PITCH) {
        if (!cone_contact(f, ps->c, ps->contact[FSA_WHEEL_F], ps->normal[FSA_WHEEL_F], v->mu_x, c0) ||
            !cone_contact(f, ps->c, rear, rear_n, v->mu_x, c1)) {
            return FSA_E_DEGENERATE;
        }
        return FSA_OK;
    }
    if (!cone_contact(f, ps->c, ps->contact[FSA_WHEEL_RL], ps->normal[FSA_WHEEL_RL], v->mu_y, c0) ||
        !cone_contact(f, ps->c, ps->contact[FSA_WHEEL_RR], ps->normal[FSA_WHEEL_RR], v->mu_y, c1)) {
        return FSA_E_DEGENERATE;
    }
    return FSA_OK;
}

fsa_status fsa_plane_build(const fsa_vehicle *v, const fsa_path_point *pt, fsa_plane_id id,
                           fsa_plane_problem *out)
{
    frame2 f;
    if (v == NULL || pt == NULL || out == NULL || (int)id < 0 || id >= FSA_PLANES) {
        return FSA_E_ARG;
    }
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
    return build_contacts(v, &pt->pose, id, &f, pt->w_s.z, out);
}

/* ---- Reduction to half-planes (MODEL.md "From forces to half-planes") - */

/* E (3x4): columns are contact force-basis vectors with their moments
 * r x d (2-D cross, the moment about the plane's axis). */
static void build_e(const fsa_plane_problem *pp, double e[3][4])
{
    int i;
    for (i = 0; i < 2; ++i) {
        const fsa_plane_contact *c = &pp->contact[i];
        e[0][2 * i] = c->d1.a;
        e[1][2 * i] = c->d1.b;
        e[2][2 * i] = fsa_v2_cross(c->r, c->d1);
        e[0][2 * i + 1] = c->d2.a;
        e[1][2 * i + 1] = c->d2.b;
        e[2][2 * i + 1] = fsa_v2_cross(c->r, c->d2);
    }
}

static double det3(double a00, double a01, double a02, double a10, double a11, double a12,
                   double a20, double a21, double a22)
{
    return a00 * (a11 * a22 - a12 * a21) - a01 * (a10 * a22 - a12 * a20) +
           a02 * (a10 * a21 - a11 * a20);
}

/* Null vector of E from its signed 3x3 minors (the generalised cross
 * product of the three rows): E v = 0 exactly in exact arithmetic. */
static void null_vector(double e[3][4], double v[4])
{
    int j;
    for (j = 0; j < 4; ++j) {
        int c[3], k, n = 0;
        for (k = 0; k < 4; ++k) {
            if (k != j) {
                c[n++] = k;
            }
        }
        v[j] = ((j % 2) ? -1.0 : 1.0) *
               det3(e[0][c[0]], e[0][c[1]], e[0][c[2]], e[1][c[0]], e[1][c[1]], e[1][c[2]],
                    e[2][c[0]], e[2][c[1]], e[2][c[2]]);
    }
}

/* Pseudo-inverse M = E^T (E E^T)^-1 (4x3), valid when E has rank 3. */
static int pseudo_inverse(double e[3][4], double m[4][3])
{
    double g[3][3], inv[3][3], det;
    int r, c, k;
    for (r = 0; r < 3; ++r) {
        for (c = 0; c < 3; ++c) {
            g[r][c] = 0.0;
            for (k = 0; k < 4; ++k) {
                g[r][c] += e[r][k] * e[c][k];
            }
        }
    }
    det = det3(g[0][0], g[0][1], g[0][2], g[1][0], g[1][1], g[1][2], g[2][0], g[2][1], g[2][2]);
    if (!(fabs(det) > 0.0) || !isfinite(det)) {
        return 0;
    }
    for (r = 0; r < 3; ++r) {
        for (c = 0; c < 3; ++c) {
            /* inverse = adjugate / det; cofactor of (c, r) */
            int r0 = (c + 1) % 3, r1 = (c + 2) % 3, c0 = (r + 1) % 3, c1 = (r + 2) % 3;
            inv[r][c] = (g[r0][c0] * g[r1][c1] - g[r0][c1] * g[r1][c0]) / det;
        }
    }
    for (k = 0; k < 4; ++k) {
        for (c = 0; c < 3; ++c) {
            m[k][c] = e[0][k] * inv[0][c] + e[1][k] * inv[1][c] + e[2][k] * inv[2][c];
        }
    }
    return 1;
}

static double row_norm(const double *r, int n)
{
    double s = 0.0;
    int i;
    for (i = 0; i < n; ++i) {
        s += r[i] * r[i];
    }
    return sqrt(s);
}

/* Friction rows A phi <= b of the problem; returns their number. */
static int friction_rows(const fsa_plane_problem *pp, double a[MAX_ROWS][4], double b[MAX_ROWS])
{
    int i, n = 0, k;
    for (i = 0; i < 2; ++i) {
        const fsa_plane_contact *c = &pp->contact[i];
        int p1 = 2 * i, p2 = 2 * i + 1;
        double sgn;
        for (sgn = -1.0; sgn <= 1.0; sgn += 2.0) {
            for (k = 0; k < 4; ++k) {
                a[n][k] = 0.0;
            }
            if (pp->friction == FSA_FRICTION_CONE) {
                /* +-phi_t - mu phi_n <= 0: the two edges of the cone. */
                a[n][p2] = sgn;
                a[n][p1] = -c->mu2;
                b[n] = 0.0;
            } else {
                a[n][p1] = sgn; /* |phi_1| <= mu1 N */
                b[n] = c->mu1 * c->load_n;
            }
            n++;
            if (pp->friction == FSA_FRICTION_BOX) {
                for (k = 0; k < 4; ++k) {
                    a[n][k] = 0.0;
                }
                a[n][p2] = sgn; /* |phi_2| <= mu2 N */
                b[n] = c->mu2 * c->load_n;
                n++;
            }
        }
        if (pp->friction == FSA_FRICTION_CONE && !(c->mu2 > 0.0)) {
            /* Without friction the edges only pin phi_t = 0: keep the
             * no-lift-off row phi_n >= 0 explicitly. */
            for (k = 0; k < 4; ++k) {
                a[n][k] = 0.0;
            }
            a[n][p1] = -1.0;
            b[n] = 0.0;
            n++;
        }
    }
    return n;
}

/* Reduce every friction row to alpha sdd + beta x + gamma + lambda h <= 0,
 * each row scaled to |A| = 1 and v to |v| = 1 so that values are newtons.
 * Returns the row count, or -1 if E is rank-deficient. */
static int reduce_rows(const fsa_plane_problem *pp, row rows[MAX_ROWS])
{
    double e[3][4], v[4], m[4][3], a[MAX_ROWS][4], b[MAX_ROWS];
    double u3[3], v3[3], q3[3], pu[4], pv[4], pq[4], vn, vol;
    int n, j, k;
    build_e(pp, e);
    null_vector(e, v);
    vn = row_norm(v, 4);
    vol = row_norm(e[0], 4) * row_norm(e[1], 4) * row_norm(e[2], 4);
    if (!(vn > FSA_RANK_TOL * vol) || !pseudo_inverse(e, m)) {
        return -1;
    }
    /* E phi = U sdd + V x + Q (MODEL.md "Planar projections"). */
    u3[0] = pp->mass_kg * pp->t.a; u3[1] = pp->mass_kg * pp->t.b; u3[2] = pp->inertia_kgm2 * pp->w_s;
    v3[0] = pp->mass_kg * pp->k.a; v3[1] = pp->mass_kg * pp->k.b; v3[2] = pp->inertia_kgm2 * pp->w_ss;
    q3[0] = -pp->mass_kg * pp->g.a; q3[1] = -pp->mass_kg * pp->g.b; q3[2] = 0.0;
    for (k = 0; k < 4; ++k) {
        pu[k] = m[k][0] * u3[0] + m[k][1] * u3[1] + m[k][2] * u3[2];
        pv[k] = m[k][0] * v3[0] + m[k][1] * v3[1] + m[k][2] * v3[2];
        pq[k] = m[k][0] * q3[0] + m[k][1] * q3[1] + m[k][2] * q3[2];
        v[k] /= vn;
    }
    n = friction_rows(pp, a, b);
    for (j = 0; j < n; ++j) {
        double an = row_norm(a[j], 4);
        row *r = &rows[j];
        r->alpha = r->beta = r->gamma = r->h = 0.0;
        for (k = 0; k < 4; ++k) {
            r->alpha += a[j][k] * pu[k];
            r->beta += a[j][k] * pv[k];
            r->gamma += a[j][k] * pq[k];
            r->h += a[j][k] * v[k];
        }
        r->gamma -= b[j];
        r->alpha /= an; r->beta /= an; r->gamma /= an; r->h /= an;
    }
    return n;
}

/* |h| below this (rows and v are unit) counts as h = 0. */
#define H_ZERO_TOL 1e-12

static int h_sign(double h)
{
    return h > H_ZERO_TOL ? 1 : (h < -H_ZERO_TOL ? -1 : 0);
}

/* Emit one half-plane, or flag infeasibility when it has no (a, b) part.
 * Returns 0, or -1 when hp is full (never silently drop a constraint). */
static int emit(double a, double b, double c, int label, double force_scale,
                fsa_halfplane *hp, int *n_hp, int *infeasible)
{
    fsa_halfplane h;
    if (fsa_halfplane_make(a, b, c, label, &h) == FSA_OK) {
        if (*n_hp >= FSA_PLANE_MAX_HP) {
            return -1;
        }
        hp[(*n_hp)++] = h;
    } else if (c > 1e-9 * force_scale) {
        *infeasible = 1;
    }
    return 0;
}

fsa_status fsa_plane_halfplanes(const fsa_plane_problem *pp, int label, fsa_halfplane *hp,
                                int *n_hp, int *infeasible)
{
    row rows[MAX_ROWS];
    int n, j, k, full = 0;
    double force_scale;
    if (pp == NULL || hp == NULL || n_hp == NULL || infeasible == NULL) {
        return FSA_E_ARG;
    }
    *n_hp = 0;
    *infeasible = 0;
    n = reduce_rows(pp, rows);
    if (n < 0) {
        return FSA_E_DEGENERATE;
    }
    force_scale = pp->mass_kg * FSA_G0;
    for (j = 0; j < n; ++j) {
        int sj = h_sign(rows[j].h);
        if (sj == 0) {
            full |= emit(rows[j].alpha, rows[j].beta, rows[j].gamma, label, force_scale, hp,
                         n_hp, infeasible);
        }
        for (k = 0; sj > 0 && k < n; ++k) {
            /* Fourier-Motzkin: (-h_k) row_j + h_j row_k <= 0 eliminates lambda. */
            double wj = -rows[k].h, wk = rows[j].h;
            if (h_sign(rows[k].h) >= 0) {
                continue;
            }
            full |= emit(wj * rows[j].alpha + wk * rows[k].alpha, wj * rows[j].beta + wk * rows[k].beta,
                         wj * rows[j].gamma + wk * rows[k].gamma, label, force_scale, hp,
                         n_hp, infeasible);
        }
    }
    return full ? FSA_E_CAPACITY : FSA_OK;
}

int fsa_plane_point_feasible(const fsa_plane_problem *pp, double sdd, double x, double tol_n)
{
    row rows[MAX_ROWS];
    double lo = -INFINITY, hi = INFINITY;
    int n, j;
    if (pp == NULL) {
        return -1;
    }
    n = reduce_rows(pp, rows);
    if (n < 0) {
        return -1;
    }
    for (j = 0; j < n; ++j) {
        double val = rows[j].alpha * sdd + rows[j].beta * x + rows[j].gamma;
        int s = h_sign(rows[j].h);
        if (s == 0 && val > tol_n) {
            return 0;
        }
        if (s > 0 && -(val - tol_n) / rows[j].h < hi) {
            hi = -(val - tol_n) / rows[j].h;
        }
        if (s < 0 && -(val - tol_n) / rows[j].h > lo) {
            lo = -(val - tol_n) / rows[j].h;
        }
    }
    return lo <= hi;
}
