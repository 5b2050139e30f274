# Electromechanical coupling: sampling clock, contact loads -> Hertz areas -> network.
bearingsim_add_library(coupling PUBLIC bearingsim::mechanics bearingsim::electrics)
