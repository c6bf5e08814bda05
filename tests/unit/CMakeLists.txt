# --- core ---
