# SPDX-License-Identifier: BSD-3-Clause
"""libepipolar for Python: statistically optimal fundamental matrices and
two-view reconstruction (Kanatani & Sugaya), in NumPy terms.

Conventions (the C library's, shared with OpenCV):

- points: (N, 2) array-likes of pixel coordinates, x right, y down; row i
  of ``x1`` (image 1) corresponds to row i of ``x2`` (image 2);
- F: (3, 3), ``x2_h^T F x1_h = 0`` with ``x_h = (x, y, 1)``, unit Frobenius
  norm, rank 2, the entry of largest magnitude positive;
- camera frame: x right, y down, z forward; pose ``X2 = R X1 + t`` with
  ``|t| = 1`` unless a scale is given;
- errors: failures raise :class:`EpipolarError` subclasses and return
  nothing; warnings are :class:`EpipolarWarning` subclasses emitted with
  the result returned.

The C declarations come from the cdef generated from epipolar.h at build
time; ``epipolar.ffi`` / ``epipolar.lib`` expose them raw.
"""
from ._epipolar import ffi, lib
from ._errors import *  # noqa: F401,F403
from ._errors import __all__ as _errors_all
from ._fmat import *  # noqa: F401,F403
from ._fmat import __all__ as _fmat_all
from ._hmat import *  # noqa: F401,F403
from ._hmat import __all__ as _hmat_all
from ._recon import *  # noqa: F401,F403
from ._recon import __all__ as _recon_all
from ._geometry import *  # noqa: F401,F403
from ._geometry import __all__ as _geometry_all
from ._emat import *  # noqa: F401,F403
from ._emat import __all__ as _emat_all
from ._batch import *  # noqa: F401,F403
from ._batch import __all__ as _batch_all
from ._many import *  # noqa: F401,F403
from ._many import __all__ as _many_all

#: version of the C header this package was built against ("MAJOR.MINOR.PATCH")
__version__ = "%d.%d.%d" % (lib.EPI_VERSION_MAJOR, lib.EPI_VERSION_MINOR, lib.EPI_VERSION_PATCH)
#: version of the libepipolar shared library actually loaded
library_version = ffi.string(lib.epi_version_string()).decode("ascii")

__all__ = ["ffi", "lib", "library_version"] + list(_errors_all) + list(_fmat_all) + list(_recon_all)
__all__ += list(_geometry_all)
__all__ += list(_emat_all)
__all__ += list(_batch_all)
__all__ += list(_hmat_all)
__all__ += list(_many_all)

