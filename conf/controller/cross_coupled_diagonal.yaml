# The diagonal partner of cross_coupled (SPEC 15): the same law with L replaced by its diagonal
# diag(L) = 2 I, e*_i = e_i + 2 beta integral(e_i): each leg keeps its own gains, the legs are not
# coupled. Same keys and defaults as controller=cross_coupled.
defaults:
  - /schema/controller/cross_coupled_diagonal@_here_
  - _self_
