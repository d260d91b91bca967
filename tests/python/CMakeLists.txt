# `import pta` (python/) from Debian's python3: a scenario in process with its verdict asserted from Python, and the
# pytest example of the scenario library, passing against pta-controller and failing against the wrong-sign build.
set(PTA_PYTHON_ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/${PTA_PYTHON_DIR};PTA_BUILD=${PROJECT_BINARY_DIR};PTA_SOURCE=${PROJECT_SOURCE_DIR}")
add_test(NAME python.runs_paper_fig7_in_process
         COMMAND /usr/bin/python3 -c "import pta, sys, tempfile; r = pta.run(sys.argv[1], inproc=True, out=tempfile.mkdtemp()); print(r['verdict'], [c['name'] for c in r['checks'] if not c['passed']]); assert r['verdict'] == 'pass' and r['passed'] and r['signals']['z_m'].size == 10000, r['verdict']; declared = [(c['kind'], c['move'], c['limit']) for c in pta.load_scenario(sys.argv[1])['checks']]; judged = [(c['kind'], c['move'], c['limit']) for c in r['checks']]; assert declared and all(d in judged for d in declared), (declared, judged)"
                 ${PROJECT_SOURCE_DIR}/scenarios/paper_fig7.yaml)
add_test(NAME python.pytest_example
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/pytest_example.py)
add_test(NAME python.pythonic COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/pythonic.py)
set_tests_properties(python.runs_paper_fig7_in_process python.pytest_example python.pythonic PROPERTIES
                     LABELS python TIMEOUT 300 ENVIRONMENT "${PTA_PYTHON_ENVIRONMENT}")
