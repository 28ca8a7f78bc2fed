# Reference for tests/analyses/test_forces.cpp: R's default quantile (type 7) and mean.
# Run: Rscript tests/reference/analyses/quantile_type7.R
x <- c(3, 1, 4, 1, 5, 9, 2, 6)
print(sprintf("%.17g", quantile(x, c(0, 0.25, 0.5, 0.75, 1), type = 7)))
y <- c(10, 20)
print(sprintf("%.17g", quantile(y, 0.75, type = 7)))
z <- c(2.5, 7.25, 1.125, 9.0, 4.75)
print(sprintf("%.17g", c(mean(z), sd(z))))
