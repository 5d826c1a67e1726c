// The two BLAS routines the models use, declared once (Debian links the reference BLAS and
// runs OpenBLAS through its alternatives system). Column-major, Fortran calling convention.
#pragma once

extern "C" {
/// C = alpha A^T A + beta C (trans "T") or alpha A A^T + beta C (trans "N"); one triangle of C.
void dsyrk_(const char* uplo, const char* trans, const int* n, const int* k, const double* alpha, const double* a,
            const int* lda, const double* beta, double* c, const int* ldc);
/// C = alpha op(A) op(B) + beta C.
void dgemm_(const char* ta, const char* tb, const int* m, const int* n, const int* k, const double* alpha, const double* a,
            const int* lda, const double* b, const int* ldb, const double* beta, double* c, const int* ldc);
}
