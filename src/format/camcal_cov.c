/*
 * camcal_cov.c - the covariance of a camcal file (camcal(5),
 * design §4.13): written as the parameters' names and the matrix, read
 * back only when the names are those of the camera's model, in order,
 * and the matrix is a covariance (symmetric, positive semidefinite), so
 * that a hand-edited file never gives a silently wrong 1-sigma.
 */
#include <math.h>
#include <string.h>

#include "internal.h"
#include "cov.h"
#include "emit.h"
#include "reader.h"

void cci_put_covariance(cci_ye *y, const cc_calib *c)
{
	const cc_covariance *cv = &c->cov;

	if (cv->n <= 0)
		return;
	cci_ye_str(y, "covariance");
	cci_ye_map(y, 0);
	cci_ye_str(y, "names");
	cci_ye_seq(y, 1);
	for (int k = 0; k < cv->n; k++)
		cci_ye_str(y, cc_param_name(c->cam.dist.model, cv->idx[k]));
	cci_ye_seq_end(y);
	cci_ye_str(y, "matrix"), cci_ye_mat(y, cv->C, cv->n, cv->n);
	cci_ye_map_end(y);
}

/* The parameter a name stands for in this camera, or -1. */
static int param_of(const cc_calib *c, const char *name)
{
	int nd = cc_dist_count(&c->cam.dist);

	for (int i = 0; i < CC_P_ALL && name != NULL; i++) {
		const char *s;
		if (i >= CC_P_D0 + nd && i < CC_P_COUNT)
			continue;
		if ((s = cc_param_name(c->cam.dist.model, i)) != NULL &&
		    strcmp(s, name) == 0)
			return i;
	}
	return -1;
}

/* The names: the model's parameters, ascending, the pose's six exactly
   when the camera has a pose. */
static cc_status get_names(cci_yr *r, yaml_node_t *m, const cc_calib *c,
                           cc_covariance *cv, cc_error *err)
{
	yaml_node_t *list;
	yaml_node_item_t *it;
	int npose = 0;
	cc_status s;

	if ((s = cci_rd_get(r, m, "covariance", "names", YAML_SEQUENCE_NODE,
	                    1, &list, err)))
		return s;
	cv->n = 0;
	for (it = list->data.sequence.items.start;
	     it < list->data.sequence.items.top; it++) {
		yaml_node_t *e = yaml_document_get_node(&r->doc, *it);
		const char *t = cci_yr_text(e);
		int q = param_of(c, t);
		if (q < 0 || cv->n >= CC_P_ALL ||
		    (cv->n > 0 && q <= cv->idx[cv->n - 1]))
			return cci_fail(err, CC_ERR_FORMAT, r->name, cci_rd_line(e),
			               "'covariance.names': '%.40s' is not a "
			               "parameter of this %s camera, or out of order "
			               "(alpha beta theta_rad x0 y0, the "
			               "coefficients, rx ry rz tx ty tz)",
			               t ? t : "?", cc_dist_name(c->cam.dist.model));
		npose += q >= CC_P_RX;
		cv->idx[cv->n++] = q;
	}
	if (cv->n == 0 || npose != (c->has_pose ? 6 : 0))
		return cci_fail(err, CC_ERR_FORMAT, r->name,
		               cci_rd_at(r, m, "names"), "'covariance.names' "
		               "must name %s", cv->n == 0 ? "its parameters"
		               : c->has_pose ? "the pose's rx ry rz tx ty tz: the "
		               "camera has a pose" : "no pose parameter: the camera "
		               "has no pose");
	return CC_OK;
}

/*
 * The file's uncertainty, when it has one, is the covariance's diagonal
 * (camcal(5)): a 1-sigma that disagrees with it by more than a relative
 * 1e-4 (the two are formed from the same solve, so they agree far
 * closer), or one for a parameter the covariance has no row for, is
 * refused, so that info and project --sigma never tell two stories.
 */
static cc_status check_sigma(cci_yr *r, yaml_node_t *root,
                             const cc_calib *c, const cc_covariance *cv,
                             cc_error *err)
{
	static const char *const in_names[] = { "alpha", "beta", "theta_deg",
	                                        "x0", "y0" };
	yaml_node_t *u = cci_yr_get(r, root, "uncertainty");
	int nd = cc_dist_count(&c->cam.dist);

	if (u == NULL || u->type != YAML_MAPPING_NODE)
		return CC_OK;
	for (int q = 0; q < CC_P_D0 + nd && q < CC_P_COUNT; q++) {
		const char *key = q < CC_P_D0 ? in_names[q]
		                              : cc_param_name(c->cam.dist.model, q);
		double k = q == CC_P_THETA ? 180 / CC_PI : 1, d;
		int a = 0;

		if (!(c->sigma[q] >= 0) || cci_yr_get(r, u, key) == NULL)
			continue;
		while (a < cv->n && cv->idx[a] != q)
			a++;
		if (a == cv->n)
			return cci_fail(err, CC_ERR_FORMAT, r->name,
			               cci_rd_at(r, u, key), "'uncertainty.%s' is "
			               "given, but 'covariance' has no row for %s "
			               "(a fixed parameter has no 1-sigma)", key,
			               cc_param_name(c->cam.dist.model, q));
		d = sqrt(cv->C[a * cv->n + a]);
		if (!(fabs(c->sigma[q] - d) <= 1e-4 * d))
			return cci_fail(err, CC_ERR_FORMAT, r->name,
			               cci_rd_at(r, u, key), "'uncertainty.%s' is "
			               "%.17g, but the square root of its variance in "
			               "'covariance' is %.17g: the uncertainty is the "
			               "covariance's diagonal", key, c->sigma[q] * k,
			               d * k);
	}
	return CC_OK;
}

cc_status cci_read_covariance(cci_yr *r, yaml_node_t *root, cc_calib *c,
                              cc_error *err)
{
	cc_covariance cv;
	yaml_node_t *m;
	int bi, bj, rc;
	double eig;
	cc_status s;

	if ((s = cci_rd_get(r, root, NULL, "covariance", YAML_MAPPING_NODE, 0,
	                    &m, err)) || m == NULL)
		return s;
	if ((s = get_names(r, m, c, &cv, err)) ||
	    (s = cci_rd_rows(r, m, "covariance", "matrix", cv.C, cv.n, cv.n,
	                     err)))
		return s;
	rc = cci_cov_validate(cv.C, cv.n, &bi, &bj, &eig);
	if (rc == 1)
		return cci_fail(err, CC_ERR_FORMAT, r->name,
		               cci_rd_at(r, m, "matrix"), "'covariance.matrix' is "
		               "not symmetric: [%d][%d] = %.17g but [%d][%d] = %.17g",
		               bi, bj, cv.C[bi * cv.n + bj], bj, bi,
		               cv.C[bj * cv.n + bi]);
	if (rc == 2)
		return cci_fail(err, CC_ERR_FORMAT, r->name,
		               cci_rd_at(r, m, "matrix"), "'covariance.matrix' has "
		               "a negative variance: [%d][%d] = %.17g", bi, bi,
		               cv.C[bi * cv.n + bi]);
	if (rc == 4)
		return cci_fail(err, CC_ERR_FORMAT, r->name,
		               cci_rd_at(r, m, "matrix"), "'covariance.matrix' is "
		               "not positive semidefinite: the variance [%d][%d] "
		               "is 0 but the covariance [%d][%d] = %.17g", bi, bi,
		               bi, bj, cv.C[bi * cv.n + bj]);
	if (rc != 0)
		return cci_fail(err, CC_ERR_FORMAT, r->name,
		               cci_rd_at(r, m, "matrix"), "'covariance.matrix' is "
		               "not positive semidefinite (its correlation matrix "
		               "has the eigenvalue %.3g)", eig);
	if ((s = check_sigma(r, root, c, &cv, err)))
		return s;
	c->cov = cv;
	return CC_OK;
}
