// The Fortran BLAS routines we call directly (the libblas.so.3 that CHOLMOD uses too).
#pragma once

// NOLINTNEXTLINE(readability-identifier-naming): the Fortran BLAS symbol
extern "C" void dgemm_(const char* transa,
                       const char* transb,
                       const int* m,
                       const int* n,
                       const int* k,
                       const double* alpha,
                       const double* a,
                       const int* lda,
                       const double* b,
                       const int* ldb,
                       const double* beta,
                       double* c,
                       const int* ldc);
