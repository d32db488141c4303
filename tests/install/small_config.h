/* A user config header (FSA_USER_CONFIG_HEADER, tests/test_install.c): a
 * smaller map than the installed library's. */
#define FSA_GOV_MAP_DIM 128
