SELECT sex, count(*) FROM bodies GROUP BY sex;
CREATE OR REPLACE MODEL f OPTIONS (components = 3, features = (height_m, cbrt(weight_kg))) AS SELECT * FROM bodies WHERE sex = 'F';
.mode json
SELECT avg(stature(mesh)) FROM synthesize('f', 10, seed => 2, height_m => 1.7, weight_kg => 60);
EXPORT (SELECT subject, mesh FROM bodies) TO 'out' FORMAT obj OVERWRITE;
EXPLAIN DROP MODEL IF EXISTS f; -- done
