/* Per-point FSA and stability margins (see fsa/fsa.h; paper section VII,
 * MODEL.md "From forces to half-planes"). */
#include "fsa/fsa.h"

#include <math.h>
#include <stddef.h>

/* On-line tolerance of the polygon clips, in normalised half-plane units
 * (m/s^2 along the half-plane's normal). */
#define CLIP_EPS 1e-9

fsa_options fsa_options_default(void)
{
    fsa_options o;
    o.sdd_box_mps2 = FSA_SDD_BOX_DEFAULT;
    return o;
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
            m.ssm_mps2 = INFINITY; /* only the sdd box bounds it (MODEL.md) */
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
                       double sdd_box, fsa_plane_result *r)
{
    fsa_plane_problem pp;
    int infeasible = 0, i;
    double v2 = v->v_max_mps * v->v_max_mps;
    r->n_hp = 0;
    (void)fsa_polygon_box(&r->poly, -sdd_box, sdd_box, 0.0, v2);
    r->status = fsa_plane_build(v, pt, id, &pp);
    if (r->status == FSA_OK) {
        r->status = fsa_plane_halfplanes(&pp, (int)id, r->hp, &r->n_hp, &infeasible);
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
 * polygon (the same clips in the same order): start from that. */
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

/* Arguments common to both evaluations; the sdd box in *sdd_box. */
static fsa_status check_point(const fsa_vehicle *v, const fsa_path_point *pt,
                              const fsa_options *opt, double *sdd_box)
{
    if (v == NULL || pt == NULL || fsa_vehicle_validate(v) != FSA_OK || pt->status != FSA_OK) {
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
    if (out == NULL || check_point(v, pt, opt, &sdd_box) != FSA_OK) {
        return FSA_E_ARG;
    }
    out->status = FSA_OK;
    out->ssm_plane = FSA_LIMIT_NONE;
    for (p = 0; p < FSA_PLANES; ++p) {
        eval_plane(v, pt, (fsa_plane_id)p, sdd_box, &out->plane[p]);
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

fsa_status fsa_eval_point_total(const fsa_vehicle *v, const fsa_path_point *pt,
                                const fsa_options *opt, fsa_polygon *total, int *dsm_plane)
{
    double sdd_box, v2;
    fsa_status st = FSA_OK;
    int p;
    if (total == NULL || check_point(v, pt, opt, &sdd_box) != FSA_OK) {
        return FSA_E_ARG;
    }
    v2 = v->v_max_mps * v->v_max_mps;
    (void)fsa_polygon_box(total, -sdd_box, sdd_box, 0.0, v2);
    /* Plane by plane in fsa_eval_point's order, so the totals agree; once
     * the FSA is empty the remaining planes cannot change it. */
    for (p = 0; p < FSA_PLANES && total->n > 0; ++p) {
        fsa_plane_problem pp;
        fsa_status sp = fsa_plane_build(v, pt, (fsa_plane_id)p, &pp);
        if (sp == FSA_OK) {
            sp = fsa_plane_clip(&pp, p, CLIP_EPS, total);
        }
        if (sp != FSA_OK) {
            total->n = 0;
            st = sp;
        }
    }
    if (dsm_plane != NULL) {
        *dsm_plane = fsa_dsm_label(total, v2);
    }
    return st;
}
