/* The total FSA under a vehicle's model choice (see fsa/model.h). */
#include "fsa/model.h"
#include "fsa/internal/valid_vehicle.h"

#include <stddef.h>

fsa_x3_options fsa_model_x3_options(const fsa_vehicle *v, const fsa_options *opt)
{
    fsa_x3_options o = fsa_x3_options_default();
    o.sides = v->model.friction_sides;
    o.pyramid = v->model.friction;
    o.gyroscopic = v->model.gyroscopic;
    if (opt != NULL) {
        o.sdd_box_mps2 = opt->sdd_box_mps2;
    }
    return o;
}

fsa_status fsa_model_x3_problem(const fsa_vehicle *v, const fsa_path_point *pt,
                                const fsa_terrain *terrain, fsa_x3_problem *out)
{
    if (v == NULL) {
        return FSA_E_ARG;
    }
    return v->model.contacts == FSA_CONTACTS_FOUR ? fsa_x3_build_four(v, pt, terrain, out)
                                                  : fsa_x3_build_tricycle(v, pt, out);
}

/* The exact model's FSA into total for a validated v; its status. */
static fsa_status eval_exact(const fsa_vehicle *v, const fsa_path_point *pt,
                             const fsa_terrain *terrain, const fsa_options *opt, fsa_x3_work *work,
                             fsa_polygon *total, int *exact)
{
    fsa_x3_problem prob;
    fsa_x3_result res;
    fsa_x3_options o;
    fsa_status st;
    if (work == NULL) {
        return FSA_E_ARG;
    }
    st = v->model.contacts == FSA_CONTACTS_FOUR ? fsa_x3_build_four_valid(v, pt, terrain, &prob)
                                                : fsa_x3_build_tricycle_valid(v, pt, &prob);
    if (st != FSA_OK) {
        return st;
    }
    o = fsa_model_x3_options(v, opt);
    /* the map's interval box, as the planes take it (NULL: exact, bit for bit) */
    st = fsa_x3_eval_boxed(&prob, fsa_options_bounds(opt), &o, work, &res);
    if (st == FSA_OK) {
        *total = res.poly;
        *exact = res.converged;
    }
    return st;
}

/* The outputs of fsa_model_eval_total for status st: on an error the FSA
 * emptied and unlabelled. */
static fsa_status finish(fsa_status st, int lim, int conv, fsa_polygon *total, int *limit,
                         int *exact)
{
    if (st != FSA_OK) {
        total->n = 0;
        lim = FSA_LIMIT_NONE;
    }
    if (limit != NULL) {
        *limit = lim;
    }
    if (exact != NULL) {
        *exact = conv;
    }
    return st;
}

fsa_status fsa_model_eval_total_valid(const fsa_vehicle *v, const fsa_path_point *pt,
                                      const fsa_terrain *terrain, const fsa_options *opt,
                                      fsa_x3_work *work, fsa_polygon *total, int *limit,
                                      int *exact)
{
    int lim = FSA_LIMIT_NONE, conv = 1;
    fsa_status st;
    if (v == NULL || total == NULL) {
        return FSA_E_ARG;
    }
    total->n = 0;
    if (v->model.kind == FSA_MODEL_EXACT3D) {
        st = eval_exact(v, pt, terrain, opt, work, total, &conv);
        if (st == FSA_OK) {
            lim = fsa_dsm_label(total, v->v_max_mps * v->v_max_mps);
        }
    } else {
        st = fsa_eval_point_total_valid(v, pt, opt, total, &lim);
    }
    return finish(st, lim, conv, total, limit, exact);
}

fsa_status fsa_model_eval_total(const fsa_vehicle *v, const fsa_path_point *pt,
                                const fsa_terrain *terrain, const fsa_options *opt,
                                fsa_x3_work *work, fsa_polygon *total, int *limit, int *exact)
{
    /* A caller's vehicle, validated at every call (the governor's once:
     * fsa/internal/valid_vehicle.h). */
    if (v != NULL && total != NULL && fsa_vehicle_validate(v) != FSA_OK) {
        return finish(FSA_E_ARG, FSA_LIMIT_NONE, 1, total, limit, exact);
    }
    return fsa_model_eval_total_valid(v, pt, terrain, opt, work, total, limit, exact);
}
