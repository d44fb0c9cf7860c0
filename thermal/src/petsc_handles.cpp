#include "petsc_handles.hpp"

#include <stdexcept>

namespace sinter::thermal::detail {

void check_petsc(PetscErrorCode code, const char* function) {
  if (code == 0) return;
  const char* text = nullptr;
  PetscErrorMessage(code, &text, nullptr);
  throw std::runtime_error(std::string(function) + " failed: " + (text ? text : "PETSc error") + " (" +
                           std::to_string(static_cast<int>(code)) + ")");
}

VecReadView::VecReadView(Vec v) : v_(v) { check_petsc(VecGetArrayRead(v_, &a_), "VecGetArrayRead"); }
VecReadView::~VecReadView() { (void)VecRestoreArrayRead(v_, &a_); }

VecWriteView::VecWriteView(Vec v) : v_(v) { check_petsc(VecGetArray(v_, &a_), "VecGetArray"); }
VecWriteView::~VecWriteView() { (void)VecRestoreArray(v_, &a_); }

}  // namespace sinter::thermal::detail
