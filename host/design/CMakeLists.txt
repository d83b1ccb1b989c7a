# PI design from specs, Monte Carlo, firmware header, `lazo model` and `lazo design`.
