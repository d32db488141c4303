/** @file version.h @brief Library version. */
#ifndef FSA_VERSION_H
#define FSA_VERSION_H
#define FSA_VERSION_MAJOR 0
#define FSA_VERSION_MINOR 1
#define FSA_VERSION_PATCH 0
#define FSA_VERSION_STRING "0.1.0"
#endif
