/* Vehicle parameters (see fsa/vehicle.h, docs/model.md §Vehicle). */
#include "fsa/vehicle.h"

#include <math.h>
#include <stddef.h>

fsa_vehicle fsa_vehicle_default(void)
{
    fsa_vehicle v;
    v.mass_kg = 300.0;
    v.wheelbase_m = 1.6;
    v.track_m = 1.2;
    v.cg_behind_front_m = 0.8;
    v.cg_height_m = 0.6;
    v.ixx_kgm2 = 50.0;
    v.iyy_kgm2 = 80.0;
    v.izz_kgm2 = 90.0;
    v.mu_x = 0.8;
    v.mu_y = 0.7;
    v.v_max_mps = 10.0;
    v.wheel_radius_m = 0.0;
    v.load_reserve = 0.0;
    v.model.kind = FSA_MODEL_QUASI3D;
    v.model.contacts = FSA_CONTACTS_TRICYCLE;
    v.model.friction = FSA_X3_INSCRIBED;
    v.model.friction_sides = 8;
    v.model.gyroscopic = 0;
    return v;
}

static int positive(double x) { return x >= FSA_VEH_PARAM_MIN && x <= FSA_VEH_PARAM_MAX; }
static int non_negative(double x) { return x >= 0.0 && x <= FSA_VEH_PARAM_MAX; }

/* The quasi-3D model is the tricycle's (docs/model.md §Vehicle); the exact
 * model's fields are checked only when it is chosen. */
static int model_valid(const fsa_vehicle_model *m)
{
    if (m->kind == FSA_MODEL_QUASI3D) {
        return m->contacts == FSA_CONTACTS_TRICYCLE;
    }
    return m->kind == FSA_MODEL_EXACT3D &&
           (m->contacts == FSA_CONTACTS_TRICYCLE || m->contacts == FSA_CONTACTS_FOUR) &&
           (m->friction == FSA_X3_CIRCUMSCRIBED || m->friction == FSA_X3_INSCRIBED) &&
           m->friction_sides >= 3 && m->friction_sides <= FSA_X3_MAX_SIDES &&
           (m->gyroscopic == 0 || m->gyroscopic == 1);
}

fsa_status fsa_vehicle_validate(const fsa_vehicle *v)
{
    if (v == NULL) {
        return FSA_E_ARG;
    }
    if (!positive(v->mass_kg)) {
        return FSA_E_VEH_MASS;
    }
    if (!(v->load_reserve >= 0.0 && v->load_reserve <= FSA_LOAD_RESERVE_MAX)) {
        return FSA_E_VEH_RESERVE;
    }
    if (!positive(v->wheelbase_m) || !positive(v->track_m) || !positive(v->cg_height_m)) {
        return FSA_E_VEH_GEOMETRY;
    }
    /* r < h: the wheel centres below the CG, so h - r > 0 (the CG above
     * the centres' plane, as every closed form assumes). */
    if (!(v->wheel_radius_m >= 0.0 && v->wheel_radius_m < v->cg_height_m)) {
        return FSA_E_VEH_GEOMETRY;
    }
    if (!(isfinite(v->cg_behind_front_m) && v->cg_behind_front_m > 0.0 &&
          v->cg_behind_front_m < v->wheelbase_m)) {
        return FSA_E_VEH_CG;
    }
    if (!positive(v->ixx_kgm2) || !positive(v->iyy_kgm2) || !positive(v->izz_kgm2)) {
        return FSA_E_VEH_INERTIA;
    }
    if (!non_negative(v->mu_x) || !non_negative(v->mu_y)) {
        return FSA_E_VEH_FRICTION;
    }
    if (!positive(v->v_max_mps)) {
        return FSA_E_VEH_SPEED;
    }
    return model_valid(&v->model) ? FSA_OK : FSA_E_VEH_MODEL;
}

fsa_vec3 fsa_vehicle_contact_body(const fsa_vehicle *v, int w)
{
    double a = v->cg_behind_front_m, b = v->wheelbase_m - a;
    double h = v->cg_height_m, half_t = 0.5 * v->track_m;
    switch (w) {
    case FSA_WHEEL_F: return fsa_v3(a, 0.0, -h);
    case FSA_WHEEL_RL: return fsa_v3(-b, half_t, -h);
    default: return fsa_v3(-b, -half_t, -h);
    }
}

fsa_vec3 fsa_vehicle_centre_body(const fsa_vehicle *v, int w)
{
    fsa_vec3 p = fsa_vehicle_contact_body(v, w);
    p.z += v->wheel_radius_m;
    return p;
}

double fsa_vehicle_reserve_n(const fsa_vehicle *v, double share)
{
    return v->load_reserve * share * v->mass_kg * FSA_G0;
}

double fsa_vehicle_static_share(const fsa_vehicle *v, int n_contacts, int w)
{
    double front = (v->wheelbase_m - v->cg_behind_front_m) / v->wheelbase_m;
    if (n_contacts == FSA_WHEELS) {
        return w == FSA_WHEEL_F ? front : 0.5 * (1.0 - front);
    }
    return w < 2 ? 0.5 * front : 0.5 * (1.0 - front); /* FL, FR, RL, RR (exact3d.h) */
}
