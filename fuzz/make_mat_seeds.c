/* Writes the .mat seed corpus of fuzz_mat (fuzz/corpus/mat): v5 files like the
 * ones tests/core/test_io_mat.cpp writes, uncompressed and compressed, with a
 * metadata struct and odd types. Build: cc make_mat_seeds.c -lmatio; run in
 * fuzz/corpus/mat. (v7.3/HDF5 is left out: Debian's matio reads it through
 * libhdf5, whose parser is not ours to fuzz here.) */
#include <matio.h>
#include <stdint.h>
#include <string.h>

static void vec(mat_t* m, const char* name, const double* v, size_t n, enum matio_compression c) {
  size_t dims[2] = {n, 1};
  matvar_t* var = Mat_VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, (void*)v, 0);
  Mat_VarWrite(m, var, c);
  Mat_VarFree(var);
}
static void str(mat_t* m, const char* name, const char* s, enum matio_compression c) {
  size_t dims[2] = {1, strlen(s)};
  matvar_t* var = Mat_VarCreate(name, MAT_C_CHAR, MAT_T_UINT8, 2, dims, (void*)s, 0);
  Mat_VarWrite(m, var, c);
  Mat_VarFree(var);
}
static void rig(const char* path, enum matio_compression c) {
  mat_t* m = Mat_CreateVer(path, NULL, MAT_FT_MAT5);
  const double t[] = {0.0, 0.001, 0.002}, a[] = {0.0, 180.0, 360.0}, x[] = {1.0, -2.0, 3.0},
               d[] = {280.0, 281.0, 282.0}, fs[] = {1000.0};
  str(m, "rig", "RSSP-1", c);
  str(m, "scheme", "3", c);
  vec(m, "sample_rate_hz", fs, 1, c);
  vec(m, "time_s", t, 3, c);
  vec(m, "crank_angle_deg", a, 3, c);
  vec(m, "accel_x_mps2", x, 3, c);
  vec(m, "disp_x_mm", d, 3, c);
  Mat_Close(m);
}
int main(void) {
  rig("rig.mat", MAT_COMPRESSION_NONE);
  rig("rig_zlib.mat", MAT_COMPRESSION_ZLIB);
  {  /* a metadata struct, int32 trial column, tach pulse, a matrix */
    mat_t* m = Mat_CreateVer("struct.mat", NULL, MAT_FT_MAT5);
    size_t one[2] = {1, 1};
    const char* fields[2] = {"rig", "crank_speed_rpm"};
    matvar_t* st = Mat_VarCreateStruct("metadata", 2, one, fields, 2);
    size_t sd[2] = {1, 6};
    Mat_VarSetStructFieldByName(st, "rig", 0, Mat_VarCreate(NULL, MAT_C_CHAR, MAT_T_UINT8, 2, sd, "RSSP-1", 0));
    double rpm = 60.0;
    Mat_VarSetStructFieldByName(st, "crank_speed_rpm", 0, Mat_VarCreate(NULL, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, one, &rpm, 0));
    Mat_VarWrite(m, st, MAT_COMPRESSION_NONE);
    Mat_VarFree(st);
    const double t[] = {0, 0.1, 0.2, 0.3, 0.4, 0.5}, tach[] = {0, 5, 0, 0, 5, 0}, x[] = {1, 2, 3, 4, 5, 6};
    vec(m, "time_s", t, 6, MAT_COMPRESSION_NONE);
    vec(m, "tach", tach, 6, MAT_COMPRESSION_NONE);
    int32_t tr[] = {1, 1, 1, 2, 2, 2};
    size_t dims[2] = {6, 1};
    matvar_t* v = Mat_VarCreate("trial", MAT_C_INT32, MAT_T_INT32, 2, dims, tr, 0);
    Mat_VarWrite(m, v, MAT_COMPRESSION_NONE);
    Mat_VarFree(v);
    float fx[] = {1, 2, 3, 4, 5, 6};
    v = Mat_VarCreate("accel_x_mps2", MAT_C_SINGLE, MAT_T_SINGLE, 2, dims, fx, 0);
    Mat_VarWrite(m, v, MAT_COMPRESSION_NONE);
    Mat_VarFree(v);
    size_t md[2] = {2, 3};
    v = Mat_VarCreate("matrix", MAT_C_DOUBLE, MAT_T_DOUBLE, 2, md, (void*)x, 0);
    Mat_VarWrite(m, v, MAT_COMPRESSION_ZLIB);
    Mat_VarFree(v);
    Mat_Close(m);
  }
  {  /* v4 */
    mat_t* m = Mat_CreateVer("rig_v4.mat", NULL, MAT_FT_MAT4);
    const double t[] = {0.0, 0.001, 0.002}, x[] = {1.0, -2.0, 3.0};
    vec(m, "time_s", t, 3, MAT_COMPRESSION_NONE);
    vec(m, "accel_x_mps2", x, 3, MAT_COMPRESSION_NONE);
    Mat_Close(m);
  }
  return 0;
}
