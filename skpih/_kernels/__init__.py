"""Every numba kernel of skpih (private).

One package, one job per module, plain names inside:

* :mod:`.cost` - the local costs of the DTW family (squared Euclidean and
  QDTW's position plus geodesic angle, one definition of each);
* :mod:`.sweep` - the anti-diagonal wavefront of DTW over interleaved lanes,
  one pair or a block of a distance matrix, and the single-pair entry
  points;
* :mod:`.rows` - DTW of one pair row by row, for narrow Sakoe-Chiba bands
  (chosen automatically, the same results bit for bit);
* :mod:`.paths` - optimal alignment paths through one-byte direction codes,
  with exact pruning by an upper bound (DBA's alignments, ``dtw_path``);
* :mod:`.bounds` - LB_Kim and LB_Keogh lower bounds and the pruned
  nearest-prototype search;
* :mod:`.dba` - DBA's accumulation of the aligned samples;
* :mod:`.open_end` - open-end DTW of unfinished trajectories.

Conventions shared by every kernel:

* series are float64 C-contiguous arrays ``(n, d)``;
* ``radius`` is the Sakoe-Chiba radius from
  :func:`skpih._utils.validation.check_window`, ``-1`` meaning no constraint; the
  band is tslearn's ``sakoe_chiba_mask`` (for ``n <= m`` row ``i`` meets
  columns ``i - r .. i + (m - n) + r``, the mirror image for ``n > m``);
* the local cost of a cell is accumulated channel by channel,
  ``c = sum_k (a_ik - b_jk)**2``, and a cell's accumulated cost is
  ``c + min(diagonal, up, left)``: the very operations of tslearn, so results
  agree bit for bit, and every lower bound is computed with the same
  operations in the same order, which makes it a lower bound in floating
  point too (rounding is monotone);
* distances are *accumulated* (squared) costs; the public wrappers take the
  square root.

Nothing here is compiled at import: no eager signatures, one signature per
entry point in practice (the callers pass the same types), and the small
helpers are inlined into their callers (less to compile on first use).
Kernels that divide use ``error_model="numpy"`` (IEEE division, no Python
zero-division check), which keeps their loops vectorisable; their divisors
are never 0.

To time the kernels alone, without validation (as ``benchmarks/`` does):
:func:`skpih._kernels.sweep.pair_cost` ``(a, b, radius, threshold, kind,
weight)`` with float64 C-contiguous ``(n, d)`` arrays, ``radius`` from
:func:`skpih._utils.validation.check_window`, ``threshold=np.inf`` and ``kind`` one
of :data:`.cost.DEPENDENT`, :data:`.cost.PER_CHANNEL` or :data:`.cost.POSE`
(internal scalar-first quaternions); it returns the accumulated (squared)
cost, from the row kernel for narrow bands and the wavefront otherwise.
:func:`skpih._kernels.sweep.screened_pair_cost` is the same behind the
public single-pair functions' fast path (arrays straight from the user,
screened for what the validation would refuse). DBA without validation is
:func:`skpih._core.averaging.dba_core`.
"""
