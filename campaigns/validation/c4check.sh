# c4check.sh RESULT.h5 THETA: C4 steady-chute balance in the bulk: sigma_zz vs cos(theta) m_above and
# tau_xz vs sin(theta) m_above, bulk = [base_top + 3, z_surface - 3]; prints the max relative deviations.
f=$1; th=$2
get() { h5dump -m '%.17g' -d "/profiles/$1" "$f" | awk '/DATA \{/{on=1; next} /\}/{on=0} on' | tr -d '(),:' | awk '{for(i=2;i<=NF;i++) print $i}'; }
attr() { h5dump -m '%.17g' -a "/$1" "$f" | awk '/\(0\)/{print $2}'; }
zb=$(attr base_top); zs=$(attr z_surface)
paste <(get z) <(get sigma_zz) <(get tau_xz) <(get m_above) | awk -v th="$th" -v zb="$zb" -v zs="$zs" '
BEGIN { c = cos(th * 3.14159265358979 / 180); s = sin(th * 3.14159265358979 / 180) }
$1 >= zb + 3 && $1 <= zs - 3 { n++; e1 = $2 / (c * $4) - 1; e2 = $3 / (s * $4) - 1; if (e1 < 0) e1 = -e1; if (e2 < 0) e2 = -e2;
  if (e1 > m1) m1 = e1; if (e2 > m2) m2 = e2; a1 += e1; a2 += e2 }
END { printf "bulk nodes %d (z %.2f..%.2f): sigma_zz max dev %.4f mean %.4f; tau_xz max dev %.4f mean %.4f\n", n, zb + 3, zs - 3, m1, a1 / n, m2, a2 / n }'
