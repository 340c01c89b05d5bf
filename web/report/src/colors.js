// One colour per drone wherever it is drawn (tab10; the MCAP export uses the same, mcap_export.cpp).
export const PALETTE = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#17becf", "#bcbd22", "#7f7f7f"];
export const agentColor = (id) => PALETTE[id % PALETTE.length];
// Annotations are grey or black (collision limits, obstacles, the goal): a plot's coloured pixels
// are then its data, which is what the page test counts.
export const LIMIT = "#000000";
export const OBSTACLE = "#b4b4b8";
export const GOAL = "#333333";
