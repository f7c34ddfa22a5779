/*
 * rosenbrock.h - the tableau of a stiffly accurate Rosenbrock method in the form of Hairer's
 * rodas (the stage increments k_i are the unknowns; see rosenbrock.c for the step).
 */
#ifndef DOSE_ODE_ROSENBROCK_H
#define DOSE_ODE_ROSENBROCK_H

#define ROS_MAX_STAGES 8
#define ROS_MAX_DENSE 3

typedef struct rosenbrock_tableau {
    int stages;                                   /* s */
    int chained;                                  /* stages from this one on start from the
                                                     previous stage value plus its increment */
    int order;                                    /* of y1; the error estimate is one less */
    double gamma;                                 /* the diagonal: E = I / (h gamma) - J */
    double alpha[ROS_MAX_STAGES];                 /* stage i is evaluated at t + alpha_i h */
    double d[ROS_MAX_STAGES];                     /* coefficient of h df/dt in stage i */
    double a[ROS_MAX_STAGES][ROS_MAX_STAGES];     /* stage value y + sum_j a_ij k_j */
    double c[ROS_MAX_STAGES][ROS_MAX_STAGES];     /* (c_ij / h) k_j in stage i's right side */
    int ndense;                                   /* dense-output combinations w_r */
    double dense[ROS_MAX_DENSE][ROS_MAX_STAGES];  /* w_r = sum_j dense_rj k_j */
} rosenbrock_tableau_t;

extern const rosenbrock_tableau_t dose_rosenbrock_rodas4;
extern const rosenbrock_tableau_t dose_rosenbrock_rodas5p;

#endif /* DOSE_ODE_ROSENBROCK_H */
