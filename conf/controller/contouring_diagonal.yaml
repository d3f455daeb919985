# The diagonal partner of contouring (SPEC 15): the base law plus only the diagonal of the
# correction's joint-space gains K_c J_P^-T P J_P^-1 and K_cd J_P^-T P J_P^-1 (P = n n^T, or the
# identity on x, y below v_min), evaluated along the run. Same keys and defaults as
# controller=contouring.
defaults:
  - /schema/controller/contouring_diagonal@_here_
  - _self_
