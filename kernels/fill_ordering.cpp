// fill_reducing_order(): CHOLMOD's cholmod_metis / cholmod_nested_dissection / cholmod_amd on a
// zero-copy stype = +1 view of the pattern; see fill_ordering.h.
#include "kernels/fill_ordering.h"

#include <new>
#include <numeric>
#include <string>

#include "kernels/cholmod_view.h"

namespace bdflat::kernels {

Expected<std::vector<int32_t>> fill_reducing_order(const SparseMatrix& upper, Ordering ordering) {
  const auto n = static_cast<int32_t>(upper.cols());
  if (upper.rows() != upper.cols() || !upper.isCompressed())
    return make_error(ErrorCode::kInvalidArgument, "fill_reducing_order: matrix is not square CSC");
  std::vector<int32_t> perm(static_cast<size_t>(n));
  std::iota(perm.begin(), perm.end(), 0);
  if (ordering == Ordering::kNatural || n <= 1) return perm;
  cholmod_sparse A = detail::cholmod_upper_view(upper);  // the orderings read the pattern only
  cholmod_common c{};
  cholmod_start(&c);
  c.print = 0;
  c.error_handler = nullptr;
  int ok = 0;
  switch (ordering) {
    case Ordering::kMetis:
      ok = cholmod_metis(&A, nullptr, 0, /*postorder=*/1, perm.data(), &c);
      break;
    case Ordering::kNesdis: {
      std::vector<int32_t> cparent(static_cast<size_t>(n)), cmember(static_cast<size_t>(n));
      ok = cholmod_nested_dissection(&A, nullptr, 0, perm.data(), cparent.data(), cmember.data(),
                                     &c) >= 0;
      break;
    }
    case Ordering::kAmd:
    case Ordering::kAuto:
      ok = cholmod_amd(&A, nullptr, 0, perm.data(), &c);
      break;
    case Ordering::kNatural:
      ok = 1;
      break;
  }
  const int status = c.status;
  cholmod_finish(&c);
  if (status == CHOLMOD_OUT_OF_MEMORY) throw std::bad_alloc();
  if (!ok || status < CHOLMOD_OK) {
    return make_error(ErrorCode::kNumerical, std::string("CHOLMOD ordering '") +
                                                 to_string(ordering) + "' failed (status " +
                                                 std::to_string(status) + ")");
  }
  return perm;
}

}  // namespace bdflat::kernels
