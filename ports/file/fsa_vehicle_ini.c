/* File port: the [vehicle] section of an INI file (fsa_read_vehicle_ini,
 * fsa_ini_vehicle_keys, fsa_ini_check_vehicle, see fsa_files.h) over the
 * table-driven INI reader of fsa_ini.c. */
#include "fsa_files.h"

#include <stddef.h>
#include <string.h>

#include "fsa/status.h"
#include "fsa_lines.h"

static const struct veh_key {
    const char *name;
    size_t offset; /* of the double in fsa_vehicle */
} veh_keys[] = {
    {"mass", offsetof(fsa_vehicle, mass_kg)},
    {"wheelbase", offsetof(fsa_vehicle, wheelbase_m)},
    {"track", offsetof(fsa_vehicle, track_m)},
    {"cg_behind_front", offsetof(fsa_vehicle, cg_behind_front_m)},
    {"cg_height", offsetof(fsa_vehicle, cg_height_m)},
    {"ixx", offsetof(fsa_vehicle, ixx_kgm2)},
    {"iyy", offsetof(fsa_vehicle, iyy_kgm2)},
    {"izz", offsetof(fsa_vehicle, izz_kgm2)},
    {"mu_x", offsetof(fsa_vehicle, mu_x)},
    {"mu_y", offsetof(fsa_vehicle, mu_y)},
    {"v_max", offsetof(fsa_vehicle, v_max_mps)},
    {"wheel_radius", offsetof(fsa_vehicle, wheel_radius_m)}, /* optional, default 0 */
    {"load_reserve", offsetof(fsa_vehicle, load_reserve)},   /* optional, default 0 */
};
#define VEH_KEYS ((int)(sizeof veh_keys / sizeof veh_keys[0]))
/* The first VEH_REQUIRED numbers are required; the rest default to 0. */
#define VEH_REQUIRED 11

/* The model keys (optional), after the VEH_KEYS numbers in the table. */
enum { MK_MODEL, MK_CONTACTS, MK_FRICTION, MK_SIDES, MK_GYRO, MODEL_KEYS };
static const char *const model_keys[MODEL_KEYS] = {"model", "contacts", "friction",
                                                   "friction_sides", "gyroscopic"};

static double *veh_field(fsa_vehicle *v, int k)
{
    return (double *)(void *)((char *)v + veh_keys[k].offset);
}

static fsa_ini_key ini_key(const char *name, fsa_ini_type type, void *dst, size_t size,
                           int required)
{
    fsa_ini_key k;
    k.section = "vehicle";
    k.name = name;
    k.type = type;
    k.dst = dst;
    k.dst_size = size;
    k.required = required;
    return k;
}

int fsa_ini_vehicle_keys(fsa_ini_vehicle *iv, fsa_ini_key *keys, int capacity)
{
    int k;
    if (capacity < FSA_INI_VEHICLE_KEYS) {
        return -1;
    }
    memset(iv, 0, sizeof *iv);
    iv->friction_sides = 8; /* the exact model's defaults (fsa_vehicle_default) */
    for (k = 0; k < VEH_KEYS; ++k) {
        keys[k] = ini_key(veh_keys[k].name, FSA_INI_DOUBLE, veh_field(&iv->vehicle, k),
                          sizeof(double), k < VEH_REQUIRED);
    }
    keys[VEH_KEYS + MK_MODEL] =
        ini_key(model_keys[MK_MODEL], FSA_INI_STRING, iv->model, sizeof iv->model, 0);
    keys[VEH_KEYS + MK_CONTACTS] =
        ini_key(model_keys[MK_CONTACTS], FSA_INI_STRING, iv->contacts, sizeof iv->contacts, 0);
    keys[VEH_KEYS + MK_FRICTION] =
        ini_key(model_keys[MK_FRICTION], FSA_INI_STRING, iv->friction, sizeof iv->friction, 0);
    keys[VEH_KEYS + MK_SIDES] =
        ini_key(model_keys[MK_SIDES], FSA_INI_INT, &iv->friction_sides, sizeof(int), 0);
    keys[VEH_KEYS + MK_GYRO] =
        ini_key(model_keys[MK_GYRO], FSA_INI_INT, &iv->gyroscopic, sizeof(int), 0);
    return FSA_INI_VEHICLE_KEYS;
}

/* The key whose value breaks the first failing rule of
 * fsa_vehicle_validate: the first one that, replaced by the default
 * vehicle's value, changes the verdict. Locating it this way keeps the
 * physics rules in one place (the core). -1 if none does. */
static int veh_culprit(const fsa_vehicle *v, fsa_status st)
{
    fsa_vehicle def = fsa_vehicle_default();
    int k;
    for (k = 0; k < VEH_KEYS; ++k) {
        fsa_vehicle probe = *v;
        *veh_field(&probe, k) = *veh_field(&def, k);
        if (fsa_vehicle_validate(&probe) != st) {
            return k;
        }
    }
    return -1;
}

/* Index of word in words[0..n-1] (empty text: 0, the default), or -1. */
static int word_index(const char *text, const char *const *words, int n)
{
    int i;
    if (text[0] == '\0') {
        return 0;
    }
    for (i = 0; i < n; ++i) {
        if (strcmp(text, words[i]) == 0) {
            return i;
        }
    }
    return -1;
}

/* The model keys into v->model; every error names its key's line. */
static fsa_file_status parse_model(const fsa_ini_vehicle *iv, const int *line, fsa_vehicle *v,
                                   fsa_file_error *err)
{
    static const char *const kinds[] = {"quasi3d", "exact3d"};
    static const char *const contacts[] = {"tricycle", "four"};
    static const char *const frictions[] = {"inscribed", "circumscribed"};
    int kind = word_index(iv->model, kinds, 2), c = word_index(iv->contacts, contacts, 2);
    int f = word_index(iv->friction, frictions, 2), k;
    if (kind < 0) {
        return fsa_file_bad(err, line[MK_MODEL], "model must be quasi3d or exact3d, not '%s'", iv->model);
    }
    for (k = MK_CONTACTS; kind == 0 && k < MODEL_KEYS; ++k) {
        if (line[k] != 0) {
            return fsa_file_bad(err, line[k], "'%s' applies to model = exact3d only",
                       model_keys[k]);
        }
    }
    if (c < 0) {
        return fsa_file_bad(err, line[MK_CONTACTS], "contacts must be tricycle or four, not '%s'",
                   iv->contacts);
    }
    if (f < 0) {
        return fsa_file_bad(err, line[MK_FRICTION], "friction must be inscribed or circumscribed, not '%s'",
                   iv->friction);
    }
    if (iv->friction_sides < 3 || iv->friction_sides > FSA_X3_MAX_SIDES) {
        return fsa_file_bad(err, line[MK_SIDES], "friction_sides must be 3 .. %d, not %d", FSA_X3_MAX_SIDES,
                   iv->friction_sides);
    }
    if (iv->gyroscopic != 0 && iv->gyroscopic != 1) {
        return fsa_file_bad(err, line[MK_GYRO], "gyroscopic must be 0 or 1, not %d", iv->gyroscopic);
    }
    v->model.kind = kind == 0 ? FSA_MODEL_QUASI3D : FSA_MODEL_EXACT3D;
    v->model.contacts = c == 0 ? FSA_CONTACTS_TRICYCLE : FSA_CONTACTS_FOUR;
    v->model.friction = f == 0 ? FSA_X3_INSCRIBED : FSA_X3_CIRCUMSCRIBED;
    v->model.friction_sides = iv->friction_sides;
    v->model.gyroscopic = iv->gyroscopic;
    return FSA_FILE_OK;
}

fsa_file_status fsa_ini_check_vehicle(const fsa_ini_vehicle *iv, const int *key_line,
                                      fsa_vehicle *v, fsa_file_error *err)
{
    fsa_vehicle tmp = iv->vehicle;
    fsa_file_status fs = parse_model(iv, key_line + VEH_KEYS, &tmp, err);
    fsa_status st;
    int k;
    if (fs != FSA_FILE_OK) {
        return fs;
    }
    st = fsa_vehicle_validate(&tmp);
    if (st == FSA_OK) {
        *v = tmp;
        return FSA_FILE_OK;
    }
    k = veh_culprit(&tmp, st);
    if (k < 0) {
        return fsa_file_bad(err, 0, "invalid vehicle: %s", fsa_status_str(st));
    }
    return fsa_file_bad(err, key_line[k], "invalid vehicle: %s (%s = %g)", fsa_status_str(st),
               veh_keys[k].name, *veh_field(&tmp, k));
}

fsa_file_status fsa_read_vehicle_ini(const char *path, fsa_vehicle *v,
                                     fsa_file_error *err)
{
    fsa_ini_key keys[FSA_INI_VEHICLE_KEYS];
    int lines[FSA_INI_VEHICLE_KEYS];
    fsa_ini_vehicle iv;
    fsa_file_status st;
    (void)fsa_ini_vehicle_keys(&iv, keys, FSA_INI_VEHICLE_KEYS);
    st = fsa_read_ini(path, keys, FSA_INI_VEHICLE_KEYS, lines, err);
    return st == FSA_FILE_OK ? fsa_ini_check_vehicle(&iv, lines, v, err) : st;
}

