#pragma once
// RAII owners of the PETSc objects the 3D heat solver uses, and the return-code
// check that turns a PETSc error into std::runtime_error naming the call.
// Private to sinter_thermal.
#include <petscdmda.h>
#include <petscksp.h>
#include <petscvec.h>

#include <memory>
#include <string>
#include <type_traits>

namespace sinter::thermal::detail {

// Throw std::runtime_error("<function> failed: <PETSc message> (<code>)") if code != 0.
void check_petsc(PetscErrorCode code, const char* function);

template <class Handle, PetscErrorCode (*Destroy)(Handle*)>
struct PetscDeleter {
  void operator()(std::remove_pointer_t<Handle>* p) const noexcept {
    Handle h = p;
    (void)Destroy(&h);  // nothing to do about a failure while destroying
  }
};

template <class Handle, PetscErrorCode (*Destroy)(Handle*)>
using UniquePetsc = std::unique_ptr<std::remove_pointer_t<Handle>, PetscDeleter<Handle, Destroy>>;

using UniqueDM = UniquePetsc<DM, DMDestroy>;
using UniqueVec = UniquePetsc<Vec, VecDestroy>;
using UniqueMat = UniquePetsc<Mat, MatDestroy>;
using UniqueKSP = UniquePetsc<KSP, KSPDestroy>;
using UniqueScatter = UniquePetsc<VecScatter, VecScatterDestroy>;

// Scoped read-only / read-write access to a Vec's local array.
class VecReadView {
public:
  explicit VecReadView(Vec v);
  ~VecReadView();
  VecReadView(const VecReadView&) = delete;
  VecReadView& operator=(const VecReadView&) = delete;
  const PetscScalar* data() const { return a_; }
  const PetscScalar& operator[](PetscInt i) const { return a_[i]; }

private:
  Vec v_;
  const PetscScalar* a_ = nullptr;
};

class VecWriteView {
public:
  explicit VecWriteView(Vec v);
  ~VecWriteView();
  VecWriteView(const VecWriteView&) = delete;
  VecWriteView& operator=(const VecWriteView&) = delete;
  PetscScalar* data() const { return a_; }
  PetscScalar& operator[](PetscInt i) const { return a_[i]; }

private:
  Vec v_;
  PetscScalar* a_ = nullptr;
};

}  // namespace sinter::thermal::detail
