/* Per-point FSA and stability margins (see fsa/fsa.h; paper section VII,
 * docs/model.md §Half-planes). */
#include "fsa/fsa.h"
#include "fsa/internal/valid_vehicle.h"

#include <math.h>
#include <stddef.h>

/* On-line tolerance of the polygon clips, in normalised half-plane units
 * (m/s^2 along the half-plane's normal). */
#define CLIP_EPS 1e-9

fsa_options fsa_options_default(void)
{
    fsa_options o;
    o.sdd_box_mps2 = FSA_SDD_BOX_DEFAULT;
#if FSA_PLANE_BOUNDS
    o.bounds.k_m1 = 0.0;
    o.bounds.w_ss[0] = o.bounds.w_ss[1] = o.bounds.w_ss[2] = 0.0;
    o.bounds.tilt_rad = 0.0;
    o.bounds.k_course_m1 = 0.0;
#endif
    return o;
}

int fsa_geom_bounds_empty(const fsa_geom_bounds *b)
{
    return b == NULL || !(b->k_m1 > 0.0 || b->w_ss[0] > 0.0 || b->w_ss[1] > 0.0 ||
                          b->w_ss[2] > 0.0 || b->tilt_rad > 0.0 || b->k_course_m1 > 0.0);
}

double fsa_geom_k_half(const fsa_geom_bounds *b, fsa_vec3 e, fsa_vec3 t, fsa_vec3 up)
{
    fsa_vec3 n = fsa_v3_cross(up, t);
    double len = fsa_v3_norm(n), along;
    if (!(b->k_course_m1 > 0.0)) {
        return b->k_m1; /* no tolerance: the map's box alone, bit for bit */
    }
    along = len > 1e-9 * fsa_v3_norm(up) * fsa_v3_norm(t) ? fabs(fsa_v3_dot(e, n)) / len : 1.0;
    return b->k_m1 + b->k_course_m1 * along;
}

const fsa_geom_bounds *fsa_options_bounds(const fsa_options *opt)
{
#if FSA_PLANE_BOUNDS
    return opt != NULL && !fsa_geom_bounds_empty(&opt->bounds) ? &opt->bounds : NULL;
#else
    (void)opt; /* no box in this build (fsa/config.h) */
    return NULL;
#endif
}

/* The plane's box on V and Q from the geometry's (docs/results.md "Noisy maps"):
 * a projected curvature component moves by at most |dk| (unit axes) plus
 * the course tolerance's share along that axis (fsa_geom_k_half), the
 * rotation acceleration about the plane's axis by its bound, a projected
 * gravity component by at most g0 sin(tilt) <= g0 tilt. */
static const fsa_plane_bounds *plane_bounds(const fsa_geom_bounds *g, const fsa_path_point *pt,
                                            const fsa_plane_problem *pp, fsa_plane_id id,
                                            fsa_plane_bounds *b)
{
    /* the plane's axes (a, b) as body columns, planes.c plane_axes */
    static const int col_a[FSA_PLANES] = {2, 1, 0}, col_b[FSA_PLANES] = {0, 2, 1};
    const fsa_vec3 up = {0.0, 0.0, 1.0};
    int axis = id == FSA_PLANE_PITCH ? 1 : id == FSA_PLANE_ROLL ? 0 : 2;
    if (g == NULL) {
        return NULL;
    }
    b->dv[0] = pp->mass_kg * fsa_geom_k_half(g, fsa_m3_col(&pt->pose.R, col_a[id]), pt->t, up);
    b->dv[1] = pp->mass_kg * fsa_geom_k_half(g, fsa_m3_col(&pt->pose.R, col_b[id]), pt->t, up);
    b->dv[2] = pp->inertia_kgm2 * g->w_ss[axis];
    b->dq[0] = b->dq[1] = pp->mass_kg * FSA_G0 * g->tilt_rad;
    b->dq[2] = 0.0;
    return b;
}

fsa_margins fsa_margins_of(const fsa_polygon *p, double sdd_box, int box_is_inf)
{
    fsa_margins m;
    double lo, hi;
    int found;
    double x_max = fsa_polygon_max_x(p, &found, NULL);
    m.empty = !found;
    m.dsm_mps = found && x_max > 0.0 ? sqrt(x_max) : 0.0;            /* eq. 46 */
    m.ssm_mps2 = 0.0;
    m.v_const_mps = 0.0;
    if (!found) {
        return m;
    }
    if (fsa_polygon_u_range_at(p, 0.0, CLIP_EPS, &lo, &hi) && hi > 0.0 && lo < 0.0) {
        int hi_limits = hi <= -lo;                                    /* eq. 47 */
        double side = hi_limits ? hi : -lo;
        m.ssm_mps2 = side;
        if (box_is_inf && side >= sdd_box * (1.0 - 1e-12)) {
            m.ssm_mps2 = INFINITY; /* only the sdd box bounds it (docs/model.md §Margins) */
        }
    }
    if (fsa_polygon_x_range_at(p, 0.0, CLIP_EPS, &lo, &hi) && hi > 0.0) {
        m.v_const_mps = sqrt(hi);
    }
    return m;
}

int fsa_dsm_label(const fsa_polygon *p, double v_max2)
{
    int v, prev;
    double x = fsa_polygon_max_x(p, NULL, &v);
    if (v < 0 || p->n <= 0 || x >= v_max2 * (1.0 - 1e-12)) {
        return FSA_LIMIT_NONE;
    }
    prev = (v + p->n - 1) % p->n;
    if (p->label[v] != FSA_LABEL_BOX) {
        return p->label[v];
    }
    return p->label[prev] != FSA_LABEL_BOX ? p->label[prev] : FSA_LIMIT_NONE;
}

/* One plane: build, reduce, clip its box. Errors leave an empty FSA. */
static void eval_plane(const fsa_vehicle *v, const fsa_path_point *pt, fsa_plane_id id,
                       double sdd_box, const fsa_geom_bounds *g, fsa_plane_result *r)
{
    fsa_plane_problem pp;
    fsa_plane_bounds pb;
    int infeasible = 0, i;
    double v2 = v->v_max_mps * v->v_max_mps;
    r->n_hp = 0;
    (void)fsa_polygon_box(&r->poly, -sdd_box, sdd_box, 0.0, v2);
    r->status = fsa_plane_build(v, pt, id, &pp);
    if (r->status == FSA_OK) {
        r->status = fsa_plane_halfplanes_bounded(&pp, plane_bounds(g, pt, &pp, id, &pb), (int)id, r->hp,
                                                 &r->n_hp, &infeasible);
    }
    if (r->status != FSA_OK || infeasible) {
        r->poly.n = 0;
        r->n_hp = 0;
    }
    for (i = 0; i < r->n_hp && r->poly.n > 0; ++i) {
        if (fsa_polygon_clip(&r->poly, &r->hp[i], CLIP_EPS) != FSA_OK) {
            r->poly.n = 0; /* cannot happen within FSA_POLY_MAX_VERTS; stay safe */
            r->status = FSA_E_CAPACITY;
        }
    }
    r->m = fsa_margins_of(&r->poly, sdd_box, 1);
}

/* The total FSA: the box cut by every plane's half-planes, plane by plane
 * in order. Its first stage, the box cut by plane 0's, is plane 0's own
 * polygon (the same clips in the same order): start from that. A plane
 * whose own FSA is empty empties the total (the rule the fast path applies
 * in apply_plane_rule). */
static void eval_total(double sdd_box, fsa_point_result *out)
{
    int p, i;
    out->total = out->plane[0].poly;
    for (p = 1; p < FSA_PLANES; ++p) {
        if (out->plane[p].poly.n == 0) {
            out->total.n = 0;
        }
        for (i = 0; i < out->plane[p].n_hp && out->total.n > 0; ++i) {
            if (fsa_polygon_clip(&out->total, &out->plane[p].hp[i], CLIP_EPS) != FSA_OK) {
                out->total.n = 0;
            }
        }
    }
    out->m = fsa_margins_of(&out->total, sdd_box, 1);
}

/* Arguments common to both evaluations, for a validated v; the sdd box in
 * *sdd_box. */
static fsa_status check_point(const fsa_vehicle *v, const fsa_path_point *pt,
                              const fsa_options *opt, double *sdd_box)
{
    if (v == NULL || pt == NULL || pt->status != FSA_OK) {
        return FSA_E_ARG;
    }
    *sdd_box = opt != NULL ? opt->sdd_box_mps2 : FSA_SDD_BOX_DEFAULT;
    return *sdd_box > 0.0 && *sdd_box <= FSA_SDD_BOX_MAX ? FSA_OK : FSA_E_ARG;
}

fsa_status fsa_eval_point(const fsa_vehicle *v, const fsa_path_point *pt, const fsa_options *opt,
                          fsa_point_result *out)
{
    double sdd_box;
    int p;
    if (out == NULL || v == NULL || fsa_vehicle_validate(v) != FSA_OK ||
        check_point(v, pt, opt, &sdd_box) != FSA_OK) {
        return FSA_E_ARG;
    }
    out->status = FSA_OK;
    out->ssm_plane = FSA_LIMIT_NONE;
    for (p = 0; p < FSA_PLANES; ++p) {
        eval_plane(v, pt, (fsa_plane_id)p, sdd_box, fsa_options_bounds(opt), &out->plane[p]);
        if (out->status == FSA_OK) {
            out->status = out->plane[p].status;
        }
        /* The total's slice at sd = 0 is the intersection of the planes'
         * slices, so its SSM is the least plane SSM. */
        if (isfinite(out->plane[p].m.ssm_mps2) &&
            (out->ssm_plane == FSA_LIMIT_NONE ||
             out->plane[p].m.ssm_mps2 < out->plane[out->ssm_plane].m.ssm_mps2)) {
            out->ssm_plane = p;
        }
    }
    eval_total(sdd_box, out);
    out->dsm_plane = fsa_dsm_label(&out->total, v->v_max_mps * v->v_max_mps);
    return out->status;
}

/* The box clipped by the half-planes of planes first..last in order, as
 * fsa_eval_point's total is (the same clips, so the same polygon). */
static fsa_status clip_planes(const fsa_vehicle *v, const fsa_path_point *pt, double sdd_box,
                              const fsa_geom_bounds *g, int first, int last, fsa_polygon *total)
{
    fsa_status st = FSA_OK;
    int p;
    (void)fsa_polygon_box(total, -sdd_box, sdd_box, 0.0, v->v_max_mps * v->v_max_mps);
    /* Once the FSA is empty the remaining planes cannot change it. */
    for (p = first; p <= last && total->n > 0; ++p) {
        fsa_plane_problem pp;
        fsa_plane_bounds pb;
        fsa_status sp = fsa_plane_build(v, pt, (fsa_plane_id)p, &pp);
        if (sp == FSA_OK) {
            sp = fsa_plane_clip_bounded(&pp, plane_bounds(g, pt, &pp, (fsa_plane_id)p, &pb), p, CLIP_EPS,
                                        total);
        }
        if (sp != FSA_OK) {
            total->n = 0;
            st = sp;
        }
    }
    return st;
}

/* Whether convex p may be thinner than w (its width: the least distance
 * between two parallel lines around it). width >= area / diameter >= area /
 * (bounding-box diagonal), so p is not when area > w * diagonal (compared
 * squared); a segment or a point may be. Areas from vertex 0, so that the
 * terms are of the polygon's size, not its coordinates'. */
static int may_be_thin(const fsa_polygon *p, double w)
{
    double u_lo = p->u[0], u_hi = u_lo, x_lo = p->x[0], x_hi = x_lo, a2 = 0.0;
    int i;
    for (i = 1; i < p->n; ++i) {
        int j = i + 1 < p->n ? i + 1 : 0;
        a2 += (p->u[i] - p->u[0]) * (p->x[j] - p->x[0]) - (p->u[j] - p->u[0]) * (p->x[i] - p->x[0]);
        u_lo = p->u[i] < u_lo ? p->u[i] : u_lo;
        u_hi = p->u[i] > u_hi ? p->u[i] : u_hi;
        x_lo = p->x[i] < x_lo ? p->x[i] : x_lo;
        x_hi = p->x[i] > x_hi ? p->x[i] : x_hi;
    }
    /* a2 is twice the area. */
    return !(0.25 * a2 * a2 > w * w * ((u_hi - u_lo) * (u_hi - u_lo) + (x_hi - x_lo) * (x_hi - x_lo)));
}

/* The rule of fsa_eval_point (eval_total) for the fast path: a plane whose
 * own FSA (the box cut by its half-planes alone) is empty empties the
 * total, even where clipping it into the other planes' polygon leaves a
 * sliver inside the clip tolerance. That can happen only to a thin total:
 * if plane p's own clips leave nothing, no point of the box meets all of
 * its half-planes, yet every point of the total meets them within
 * CLIP_EPS; the set of such points lies between two antiparallel of those
 * lines (width <= 2 CLIP_EPS) or inside a triangle of three (inradius
 * <= CLIP_EPS, width <= 3 CLIP_EPS). SLIVER_REL, relative to the box,
 * covers that and the rounding of coordinates up to the box's size many
 * times over; only a total that may be that thin pays for the planes' own
 * polygons. They are made in *total itself (no second polygon on the
 * stack); if none is empty the total is made again, the same clips in the
 * same order giving the same polygon. */
#define SLIVER_REL 1e-6

static fsa_status apply_plane_rule(const fsa_vehicle *v, const fsa_path_point *pt, double sdd_box,
                                   const fsa_geom_bounds *g, fsa_polygon *total)
{
    double v2 = v->v_max_mps * v->v_max_mps;
    int p;
    if (total->n == 0 || !may_be_thin(total, SLIVER_REL * (1.0 + sdd_box + v2))) {
        return FSA_OK;
    }
    /* Plane 0's own FSA is the total's first stage: not empty here. */
    for (p = 1; p < FSA_PLANES; ++p) {
        fsa_status st = clip_planes(v, pt, sdd_box, g, p, p, total);
        if (st != FSA_OK || total->n == 0) {
            total->n = 0;
            return st;
        }
    }
    return clip_planes(v, pt, sdd_box, g, 0, FSA_PLANES - 1, total);
}

fsa_status fsa_eval_point_total_valid(const fsa_vehicle *v, const fsa_path_point *pt,
                                      const fsa_options *opt, fsa_polygon *total,
                                      int *dsm_plane)
{
    double sdd_box;
    fsa_status st;
    if (total == NULL || check_point(v, pt, opt, &sdd_box) != FSA_OK) {
        return FSA_E_ARG;
    }
    /* Plane by plane in fsa_eval_point's order, so the totals agree. */
    st = clip_planes(v, pt, sdd_box, fsa_options_bounds(opt), 0, FSA_PLANES - 1, total);
    if (st == FSA_OK) {
        st = apply_plane_rule(v, pt, sdd_box, fsa_options_bounds(opt), total);
    }
    if (dsm_plane != NULL) {
        *dsm_plane = fsa_dsm_label(total, v->v_max_mps * v->v_max_mps);
    }
    return st;
}

fsa_status fsa_eval_point_total(const fsa_vehicle *v, const fsa_path_point *pt,
                                const fsa_options *opt, fsa_polygon *total, int *dsm_plane)
{
    /* A caller's vehicle, validated at every call (the governor's once:
     * fsa/internal/valid_vehicle.h). */
    if (v != NULL && fsa_vehicle_validate(v) != FSA_OK) {
        return FSA_E_ARG;
    }
    return fsa_eval_point_total_valid(v, pt, opt, total, dsm_plane);
}
