; SPDX-License-Identifier: MIT
; The ray-casting interpolator's algebra (docs/RAYCAST.md "How it is proved",
; part R2), in unbounded integers, for z3 (scripts/formal.sh, group RCINTERP).
; Each check negates a claim and must be unsat.
(set-logic QF_NIA)
(define-fun L ((a Int) (b Int) (f Int)) Int (+ (* (- 256 f) a) (* f b)))
(declare-const a Int)
(declare-const b Int)
(declare-const f Int)
(declare-const lo Int)
(declare-const hi Int)
(declare-const fx Int)
(declare-const fy Int)
(declare-const fz Int)
(declare-const v0 Int)
(declare-const v1 Int)
(declare-const v2 Int)
(declare-const v3 Int)
(declare-const v4 Int)
(declare-const v5 Int)
(declare-const v6 Int)
(declare-const v7 Int)
; A1: the lerp's form is the contract's: 256 a + f (b - a) = (256 - f) a + f b.
(push)
(assert (not (= (+ (* 256 a) (* f (- b a))) (L a b f))))
(check-sat)
(pop)
; A2: the interpolator's regrouping (x, then y, then z) is the contract's sum
; of eight products wx_a wy_b wz_c v[a + 2b + 4c], wx_0 = 256 - fx, wx_1 = fx.
(push)
(assert (not (=
  (L (L (L v0 v1 fx) (L v2 v3 fx) fy) (L (L v4 v5 fx) (L v6 v7 fx) fy) fz)
  (+ (* (- 256 fx) (- 256 fy) (- 256 fz) v0) (* fx (- 256 fy) (- 256 fz) v1)
     (* (- 256 fx) fy (- 256 fz) v2)         (* fx fy (- 256 fz) v3)
     (* (- 256 fx) (- 256 fy) fz v4)         (* fx (- 256 fy) fz v5)
     (* (- 256 fx) fy fz v6)                 (* fx fy fz v7)))))
(check-sat)
(pop)
; A3: for 0 <= f <= 256 a lerp of values in lo .. hi lies in 256 lo .. 256 hi:
; with lo = -2^(W-1), hi = 2^(W-1) - 1 that is InWidth + 8 signed bits, so
; vrc_rc_lerp's result (and each stage of the interpolator) cannot wrap.
(push)
(assert (<= 0 f 256))
(assert (<= lo a hi))
(assert (<= lo b hi))
(assert (not (<= (* 256 lo) (L a b f) (* 256 hi))))
(check-sat)
(pop)
; A4: the rounding: a sum s in 2^24 lo .. 2^24 hi (A3 three times) rounds to
; (s + 2^23) >> 24 in lo .. hi, so the value's low VoxWidth bits are all of it.
(declare-const s Int)
(push)
(assert (<= (* 16777216 lo) s (* 16777216 hi)))
(assert (not (<= lo (div (+ s 8388608) 16777216) hi)))
(check-sat)
(pop)
