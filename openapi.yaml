openapi: 3.1.0
info:
  title: LiftSim API
  description: Submit lifting tasks, follow their solve, fetch results. Errors are application/problem+json
    (RFC 9457). With LIFTSIM_API_KEYS set every route but /api/v1/health needs X-API-Key.
  version: 1.0.0
paths:
  /api/v1/health:
    get:
      tags:
      - service
      summary: 200 when the API can reach its database (no key needed)
      description: 'Async, on the event loop: it waits for no thread of the routes'' pool and for none
        of

        their database connections (db/engine.py, health_engine), and for the database at most

        HEALTH_TIMEOUT_S.'
      operationId: health_api_v1_health_get
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Health'
        '503':
          description: Service Unavailable
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
  /api/v1/example-task:
    get:
      tags:
      - service
      summary: The seed lift with every default filled in (as `liftsim example-task`)
      description: '`preset=seed` gives the seed paper''s whole problem (Table 3 body, AAOS ranges, limits
        at

        the 10 time sequences).'
      operationId: example_task_api_v1_example_task_get
      security:
      - APIKeyHeader: []
      parameters:
      - name: preset
        in: query
        required: false
        schema:
          enum:
          - default
          - seed
          type: string
          default: default
          title: Preset
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                type: object
                additionalProperties: true
                title: Response Example Task Api V1 Example Task Get
                $ref: '#/components/schemas/Task'
        '401':
          description: Unauthorized
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '422':
          description: Unprocessable Content (errors[] names each bad field)
          content: &id001
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
  /api/v1/columns:
    get:
      tags:
      - service
      summary: 'Table columns: machine key, label, display unit, rounding, verdict limits; CSV header'
      description: 'The one definition of every table column (`liftsim.export.columns`), and the data

        dictionary of the result CSV''s header (key patterns, labels, units).'
      operationId: columns_api_v1_columns_get
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                additionalProperties: true
                type: object
                title: Response Columns Api V1 Columns Get
        '401':
          description: Unauthorized
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
      security:
      - APIKeyHeader: []
  /api/v1/jobs:
    post:
      tags:
      - jobs
      summary: Submit a task
      operationId: submit_job_api_v1_jobs_post
      security:
      - APIKeyHeader: []
      parameters:
      - name: Idempotency-Key
        in: header
        required: false
        schema:
          anyOf:
          - type: string
            minLength: 1
            maxLength: 200
          - type: 'null'
          description: same key + same task returns the same job (not empty)
          title: Idempotency-Key
        description: same key + same task returns the same job (not empty)
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/Task'
      responses:
        '202':
          description: Queued; Location names the job
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/JobPublic'
          headers:
            Location:
              schema:
                type: string
        '200':
          description: 'Idempotency-Key replay: the job created earlier with this key and task'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/JobPublic'
        '401':
          description: Unauthorized
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '413':
          description: Content Too Large
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '415':
          description: Unsupported Media Type
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '422':
          description: Unprocessable Content (errors[] names each bad field)
          content: *id001
        '429':
          description: Too Many Requests
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
    get:
      tags:
      - jobs
      summary: List your jobs, newest first (keyset pagination)
      operationId: list_jobs_api_v1_jobs_get
      security:
      - APIKeyHeader: []
      parameters:
      - name: status
        in: query
        required: false
        schema:
          anyOf:
          - $ref: '#/components/schemas/JobStatus'
          - type: 'null'
          description: only jobs in this status
          title: Status
        description: only jobs in this status
      - name: cursor
        in: query
        required: false
        schema:
          anyOf:
          - type: string
            maxLength: 500
          - type: 'null'
          description: next_cursor from the previous page
          title: Cursor
        description: next_cursor from the previous page
      - name: limit
        in: query
        required: false
        schema:
          type: integer
          maximum: 100
          minimum: 1
          default: 20
          title: Limit
      - name: sweep_id
        in: query
        required: false
        schema:
          anyOf:
          - type: string
            maxLength: 36
          - type: 'null'
          title: Sweep Id
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/JobsPublic'
        '401':
          description: Unauthorized
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '422':
          description: Unprocessable Content (errors[] names each bad field)
          content: *id001
  /api/v1/jobs/{job_id}:
    get:
      tags:
      - jobs
      summary: A job's status and live progress
      operationId: read_job_api_v1_jobs__job_id__get
      security:
      - APIKeyHeader: []
      parameters:
      - name: job_id
        in: path
        required: true
        schema:
          type: string
          title: Job Id
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/JobPublic'
        '401':
          description: Unauthorized
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '404':
          description: Not Found
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '422':
          description: Unprocessable Content (errors[] names each bad field)
          content: *id001
    delete:
      tags:
      - jobs
      summary: Delete a job with its result and scene (a running one is stopped)
      operationId: delete_job_api_v1_jobs__job_id__delete
      security:
      - APIKeyHeader: []
      parameters:
      - name: job_id
        in: path
        required: true
        schema:
          type: string
          title: Job Id
      responses:
        '204':
          description: deleted
        '401':
          description: Unauthorized
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '404':
          description: Not Found
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '422':
          description: Unprocessable Content (errors[] names each bad field)
          content: *id001
  /api/v1/jobs/{job_id}/result:
    get:
      tags:
      - jobs
      summary: The result JSON; 404 until the job has one (a succeeded job, or a failed solve whose solver.outcome
        is impossible or not_found)
      operationId: read_result_api_v1_jobs__job_id__result_get
      security:
      - APIKeyHeader: []
      parameters:
      - name: job_id
        in: path
        required: true
        schema:
          type: string
          title: Job Id
      - name: if-none-match
        in: header
        required: false
        schema:
          anyOf:
          - type: string
          - type: 'null'
          description: ETag from an earlier response
          title: If-None-Match
        description: ETag from an earlier response
      responses:
        '200':
          description: the result (docs/contract.md, "Result"); more keys than these may be present
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Result'
          headers:
            ETag:
              schema:
                type: string
        '304':
          description: Not Modified (If-None-Match matched the ETag)
        '401':
          description: Unauthorized
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '404':
          description: Not Found
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '422':
          description: Unprocessable Content (errors[] names each bad field)
          content: *id001
  /api/v1/jobs/{job_id}/niosh:
    get:
      tags:
      - jobs
      summary: The NIOSH lifting equation at the task's own hand positions (needs no motion)
      description: '`analysis.niosh`''s shape, with H and V at both ends read from the task''s wrist targets

        (problem/workplace.py) rather than from a predicted motion: what a failed or impossible job

        can still say, since the lifting equation needs only where the hands start and end.'
      operationId: read_task_niosh_api_v1_jobs__job_id__niosh_get
      security:
      - APIKeyHeader: []
      parameters:
      - name: job_id
        in: path
        required: true
        schema:
          type: string
          title: Job Id
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                type: object
                additionalProperties: true
                title: Response Read Task Niosh Api V1 Jobs  Job Id  Niosh Get
        '401':
          description: Unauthorized
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '404':
          description: Not Found
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '422':
          description: Unprocessable Content (errors[] names each bad field)
          content: *id001
  /api/v1/jobs/{job_id}/scene.viser:
    get:
      tags:
      - jobs
      summary: The viser recording of the result (open in /viser/?playbackPath=...)
      operationId: read_scene_api_v1_jobs__job_id__scene_viser_get
      security:
      - APIKeyHeader: []
      parameters:
      - name: job_id
        in: path
        required: true
        schema:
          type: string
          title: Job Id
      - name: token
        in: query
        required: false
        schema:
          anyOf:
          - type: string
            maxLength: 100
          - type: 'null'
          description: signed token from the job's links.scene
          title: Token
        description: signed token from the job's links.scene
      responses:
        '200':
          description: .viser file
          content:
            application/json:
              schema: {}
            application/octet-stream:
              schema:
                type: string
                format: binary
        '401':
          description: Unauthorized
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '404':
          description: Not Found
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '422':
          description: Unprocessable Content (errors[] names each bad field)
          content: *id001
  /api/v1/jobs/{job_id}/cancel:
    post:
      tags:
      - jobs
      summary: Cancel a queued or running job
      operationId: cancel_job_api_v1_jobs__job_id__cancel_post
      security:
      - APIKeyHeader: []
      parameters:
      - name: job_id
        in: path
        required: true
        schema:
          type: string
          title: Job Id
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/JobPublic'
        '401':
          description: Unauthorized
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '404':
          description: Not Found
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '409':
          description: Conflict
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '422':
          description: Unprocessable Content (errors[] names each bad field)
          content: *id001
        '413':
          description: Content Too Large (max_body_bytes)
          content: *id001
  /api/v1/jobs/{job_id}/events:
    get:
      tags:
      - jobs
      summary: Live progress and status as Server-Sent Events
      operationId: job_events_api_v1_jobs__job_id__events_get
      security:
      - APIKeyHeader: []
      parameters:
      - name: job_id
        in: path
        required: true
        schema:
          type: string
          title: Job Id
      responses:
        '200':
          description: text/event-stream of `status` and `progress` events
          content:
            application/json:
              schema: {}
            text/event-stream:
              schema:
                type: string
        '401':
          description: Unauthorized
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '404':
          description: Not Found
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '429':
          description: Too Many Requests
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '422':
          description: Unprocessable Content (errors[] names each bad field)
          content: *id001
  /api/v1/compare:
    get:
      tags:
      - analysis
      summary: 'Compare 2-6 results: summary table and overlay series (normalised time)'
      operationId: compare_results_api_v1_compare_get
      security:
      - APIKeyHeader: []
      parameters:
      - name: ids
        in: query
        required: true
        schema:
          type: string
          maxLength: 300
          description: comma-separated job ids (2 to 6)
          title: Ids
        description: comma-separated job ids (2 to 6)
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema: {}
        '401':
          description: Unauthorized
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '404':
          description: Not Found
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '422':
          description: Unprocessable Content (errors[] names each bad field)
          content: *id001
        '429':
          description: Too Many Requests
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
  /api/v1/sweeps:
    post:
      tags:
      - analysis
      summary: 'Create a sweep: one job per grid point'
      operationId: create_sweep_api_v1_sweeps_post
      security:
      - APIKeyHeader: []
      requestBody:
        required: true
        content:
          application/json:
            schema:
              type: object
              additionalProperties: false
              description: '{base_task, grid: {dotted.path: [numbers]}, name?}'
              required:
              - base_task
              - grid
              properties:
                base_task:
                  $ref: '#/components/schemas/Task'
                grid:
                  type: object
                  minProperties: 1
                  description: dotted path of a numeric task field → its values
                  additionalProperties:
                    type: array
                    minItems: 1
                    items:
                      type: number
                name:
                  anyOf:
                  - type: string
                    maxLength: 200
                  - type: 'null'
              title: Spec
            examples:
              mass_by_height:
                value:
                  base_task:
                    box:
                      depth: 0.37
                      height: 0.365
                      mass: 9.0
                    start:
                      x: 0.49
                      y: 0.365
                    end:
                      x: 0.46
                      y: 1.37
                    duration: 1.2
                  grid:
                    box.mass:
                    - 5
                    - 10
                    - 15
                    end.y:
                    - 1.0
                    - 1.2
                    - 1.4
      responses:
        '202':
          description: queued; Location names the sweep
          content:
            application/json:
              schema: {}
        '401':
          description: Unauthorized
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '413':
          description: Content Too Large
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '415':
          description: Unsupported Media Type
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '422':
          description: Unprocessable Content (errors[] names each bad field)
          content: *id001
        '429':
          description: Too Many Requests
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
    get:
      tags:
      - analysis
      summary: Your sweeps, newest first
      operationId: list_sweeps_api_v1_sweeps_get
      security:
      - APIKeyHeader: []
      parameters:
      - name: limit
        in: query
        required: false
        schema:
          type: integer
          maximum: 100
          minimum: 1
          default: 20
          title: Limit
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema: {}
        '401':
          description: Unauthorized
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '422':
          description: Unprocessable Content (errors[] names each bad field)
          content: *id001
  /api/v1/sweeps/{sweep_id}:
    get:
      tags:
      - analysis
      summary: A sweep's progress and its table of results
      operationId: read_sweep_api_v1_sweeps__sweep_id__get
      security:
      - APIKeyHeader: []
      parameters:
      - name: sweep_id
        in: path
        required: true
        schema:
          type: string
          title: Sweep Id
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema: {}
        '401':
          description: Unauthorized
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '404':
          description: Not Found
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '422':
          description: Unprocessable Content (errors[] names each bad field)
          content: *id001
    delete:
      tags:
      - analysis
      summary: Delete a sweep and its jobs (results and scenes included)
      operationId: delete_sweep_api_v1_sweeps__sweep_id__delete
      security:
      - APIKeyHeader: []
      parameters:
      - name: sweep_id
        in: path
        required: true
        schema:
          type: string
          title: Sweep Id
      responses:
        '204':
          description: deleted
        '401':
          description: Unauthorized
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '404':
          description: Not Found
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '422':
          description: Unprocessable Content (errors[] names each bad field)
          content: *id001
  /api/v1/jobs/{job_id}/result.csv:
    get:
      tags:
      - analysis
      summary: The dense trajectory as CSV (one row per sample)
      operationId: export_csv_api_v1_jobs__job_id__result_csv_get
      security:
      - APIKeyHeader: []
      parameters:
      - name: job_id
        in: path
        required: true
        schema:
          type: string
          title: Job Id
      - name: labels
        in: query
        required: false
        schema:
          type: boolean
          description: 'add a second header row: each column''s label and unit (GET /columns has the same
            as a data dictionary)'
          default: false
          title: Labels
        description: 'add a second header row: each column''s label and unit (GET /columns has the same
          as a data dictionary)'
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema: {}
            text/csv: {}
        '401':
          description: Unauthorized
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '404':
          description: Not Found
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '422':
          description: Unprocessable Content (errors[] names each bad field)
          content: *id001
  /api/v1/jobs/{job_id}/result.sto:
    get:
      tags:
      - analysis
      summary: Joint angles and moments as an OpenSim .sto file
      operationId: export_sto_api_v1_jobs__job_id__result_sto_get
      security:
      - APIKeyHeader: []
      parameters:
      - name: job_id
        in: path
        required: true
        schema:
          type: string
          title: Job Id
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema: {}
            text/plain: {}
        '401':
          description: Unauthorized
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '404':
          description: Not Found
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '422':
          description: Unprocessable Content (errors[] names each bad field)
          content: *id001
  /api/v1/jobs/{job_id}/report.html:
    get:
      tags:
      - analysis
      summary: One-page printable report (HTML, print styles, inline SVG)
      operationId: export_report_api_v1_jobs__job_id__report_html_get
      security:
      - APIKeyHeader: []
      parameters:
      - name: job_id
        in: path
        required: true
        schema:
          type: string
          title: Job Id
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema: {}
            text/html: {}
        '401':
          description: Unauthorized
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '404':
          description: Not Found
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '422':
          description: Unprocessable Content (errors[] names each bad field)
          content: *id001
  /api/v1/jobs/{job_id}/scene.json:
    get:
      tags:
      - jobs
      summary: 'The 3D scene''s description: nodes, surfaces, cameras, legend'
      operationId: read_scene_description_api_v1_jobs__job_id__scene_json_get
      security:
      - APIKeyHeader: []
      parameters:
      - name: job_id
        in: path
        required: true
        schema:
          type: string
          title: Job Id
      - name: ghost
        in: query
        required: false
        schema:
          anyOf:
          - type: string
            maxLength: 100
          - type: 'null'
          description: id of a second job of the same owner, drawn as a translucent ghost
          title: Ghost
        description: id of a second job of the same owner, drawn as a translucent ghost
      responses:
        '200':
          description: scene description (liftsim.scene.describe)
          content:
            application/json:
              schema:
                type: object
                additionalProperties: true
                title: Response Read Scene Description Api V1 Jobs  Job Id  Scene Json Get
        '401':
          description: Unauthorized
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '404':
          description: Not Found
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '422':
          description: Unprocessable Content (errors[] names each bad field)
          content: *id001
  /api/v1/jobs/{job_id}/compare-scene.viser:
    get:
      tags:
      - jobs
      summary: The result's 3D scene with a second result as a ghost (recorded on request)
      operationId: read_compare_scene_api_v1_jobs__job_id__compare_scene_viser_get
      security:
      - APIKeyHeader: []
      parameters:
      - name: job_id
        in: path
        required: true
        schema:
          type: string
          title: Job Id
      - name: ghost
        in: query
        required: false
        schema:
          anyOf:
          - type: string
            maxLength: 100
          - type: 'null'
          description: 'required: id of a second job of the same owner, drawn as a translucent ghost'
          title: Ghost
        description: 'required: id of a second job of the same owner, drawn as a translucent ghost'
      - name: token
        in: query
        required: false
        schema:
          anyOf:
          - type: string
            maxLength: 100
          - type: 'null'
          description: signed pair token from compare-scene-link (a job's own links.scene token does not
            open a ghost)
          title: Token
        description: signed pair token from compare-scene-link (a job's own links.scene token does not
          open a ghost)
      responses:
        '200':
          description: .viser file
          content:
            application/json:
              schema: {}
            application/octet-stream:
              schema:
                type: string
                format: binary
        '401':
          description: Unauthorized
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '404':
          description: Not Found
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '422':
          description: Unprocessable Content (errors[] names each bad field)
          content: *id001
  /api/v1/jobs/{job_id}/compare-scene-link:
    get:
      tags:
      - jobs
      summary: A signed URL of the compare scene (this job with this ghost), usable without headers
      operationId: read_compare_scene_link_api_v1_jobs__job_id__compare_scene_link_get
      security:
      - APIKeyHeader: []
      parameters:
      - name: job_id
        in: path
        required: true
        schema:
          type: string
          title: Job Id
      - name: ghost
        in: query
        required: false
        schema:
          anyOf:
          - type: string
            maxLength: 100
          - type: 'null'
          description: 'required: id of a second job of yours'
          title: Ghost
        description: 'required: id of a second job of yours'
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/CompareSceneLink'
        '401':
          description: Unauthorized
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '404':
          description: Not Found
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '422':
          description: Unprocessable Content (errors[] names each bad field)
          content: *id001
  /api/v1/measurements:
    post:
      tags:
      - measurements
      summary: Upload a measured lift
      operationId: upload_measurement_api_v1_measurements_post
      security:
      - APIKeyHeader: []
      parameters:
      - name: format
        in: query
        required: false
        schema:
          enum:
          - json
          - csv
          - trc
          - mot
          - sto
          - c3d
          type: string
          description: the body's format
          default: json
          title: Format
        description: the body's format
      - name: name
        in: query
        required: false
        schema:
          anyOf:
          - type: string
            maxLength: 200
          - type: 'null'
          title: Name
      - name: stature_m
        in: query
        required: false
        schema:
          anyOf:
          - type: number
            maximum: 2.2
            minimum: 1.2
          - type: 'null'
          description: overrides the file's subject.stature_m
          title: Stature M
        description: overrides the file's subject.stature_m
      - name: mass_kg
        in: query
        required: false
        schema:
          anyOf:
          - type: number
            maximum: 160
            minimum: 30
          - type: 'null'
          title: Mass Kg
      - name: sex
        in: query
        required: false
        schema:
          anyOf:
          - enum:
            - male
            - female
            type: string
          - type: 'null'
          title: Sex
      - name: box_mass_kg
        in: query
        required: false
        schema:
          anyOf:
          - type: number
            maximum: 60
            minimum: 0
          - type: 'null'
          title: Box Mass Kg
      - name: box_depth_m
        in: query
        required: false
        schema:
          anyOf:
          - type: number
            maximum: 1.5
            exclusiveMinimum: 0
          - type: 'null'
          title: Box Depth M
      - name: box_height_m
        in: query
        required: false
        schema:
          anyOf:
          - type: number
            maximum: 1.5
            exclusiveMinimum: 0
          - type: 'null'
          title: Box Height M
      - name: box_markers
        in: query
        required: false
        schema:
          anyOf:
          - type: string
            maxLength: 500
          - type: 'null'
          description: comma-separated marker names (trc, c3d) whose mean is the box centre
          title: Box Markers
        description: comma-separated marker names (trc, c3d) whose mean is the box centre
      responses:
        '201':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/MeasurementPublic'
        '401':
          description: Unauthorized
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '413':
          description: Content Too Large
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '415':
          description: Unsupported Media Type
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '422':
          description: Unprocessable Content (errors[] names each bad field)
          content: *id001
        '429':
          description: Too Many Requests
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
      requestBody:
        required: true
        description: 'the file itself: a liftsim.measured_lift/1 JSON document, its CSV variant, an OpenSim
          .trc/.mot/.sto or a C3D file (pick with ?format=)'
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/MeasuredLift'
          text/csv:
            schema:
              type: string
          text/plain:
            schema:
              type: string
          application/octet-stream:
            schema:
              type: string
              format: binary
    get:
      tags:
      - measurements
      summary: List your measurements, newest first
      operationId: list_measurements_api_v1_measurements_get
      security:
      - APIKeyHeader: []
      parameters:
      - name: limit
        in: query
        required: false
        schema:
          type: integer
          maximum: 100
          minimum: 1
          default: 50
          title: Limit
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/MeasurementsPublic'
        '401':
          description: Unauthorized
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '422':
          description: Unprocessable Content (errors[] names each bad field)
          content: *id001
  /api/v1/measurements/{measurement_id}:
    get:
      tags:
      - measurements
      summary: A measurement's summary
      operationId: read_measurement_api_v1_measurements__measurement_id__get
      security:
      - APIKeyHeader: []
      parameters:
      - name: measurement_id
        in: path
        required: true
        schema:
          type: string
          title: Measurement Id
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/MeasurementPublic'
        '401':
          description: Unauthorized
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '404':
          description: Not Found
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '422':
          description: Unprocessable Content (errors[] names each bad field)
          content: *id001
    delete:
      tags:
      - measurements
      summary: Delete a measurement of yours
      operationId: delete_measurement_api_v1_measurements__measurement_id__delete
      security:
      - APIKeyHeader: []
      parameters:
      - name: measurement_id
        in: path
        required: true
        schema:
          type: string
          title: Measurement Id
      responses:
        '204':
          description: 'deleted: the recording and its summary (jobs made from its task stay)'
        '409':
          description: Conflict
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '401':
          description: Unauthorized
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '404':
          description: Not Found
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '422':
          description: Unprocessable Content (errors[] names each bad field)
          content: *id001
  /api/v1/measurements/{measurement_id}/data:
    get:
      tags:
      - measurements
      summary: The measured lift (liftsim.measured_lift/1 JSON)
      operationId: read_measurement_data_api_v1_measurements__measurement_id__data_get
      security:
      - APIKeyHeader: []
      parameters:
      - name: measurement_id
        in: path
        required: true
        schema:
          type: string
          title: Measurement Id
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/MeasuredLift'
        '401':
          description: Unauthorized
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '404':
          description: Not Found
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '429':
          description: Too Many Requests
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '422':
          description: Unprocessable Content (errors[] names each bad field)
          content: *id001
  /api/v1/measurements/{measurement_id}/task:
    post:
      tags:
      - measurements
      summary: The LiftSim task of the measured lift phase
      operationId: measurement_task_api_v1_measurements__measurement_id__task_post
      security:
      - APIKeyHeader: []
      parameters:
      - name: measurement_id
        in: path
        required: true
        schema:
          type: string
          title: Measurement Id
      requestBody:
        content:
          application/json:
            schema:
              anyOf:
              - $ref: '#/components/schemas/TaskOptions'
              - type: 'null'
              title: Options
      responses:
        '200':
          description: '{task, lift_phase, start_posture_deg, end_posture_deg}'
          content:
            application/json:
              schema: {}
        '401':
          description: Unauthorized
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '404':
          description: Not Found
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '415':
          description: Unsupported Media Type
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '422':
          description: Unprocessable Content (errors[] names each bad field)
          content: *id001
        '413':
          description: Content Too Large (max_body_bytes)
          content: *id001
  /api/v1/measurements/{measurement_id}/compare:
    get:
      tags:
      - measurements
      summary: Compare a job's result with the measured lift
      operationId: compare_measurement_api_v1_measurements__measurement_id__compare_get
      security:
      - APIKeyHeader: []
      parameters:
      - name: measurement_id
        in: path
        required: true
        schema:
          type: string
          title: Measurement Id
      - name: job_id
        in: query
        required: true
        schema:
          type: string
          maxLength: 36
          description: a succeeded job of yours
          title: Job Id
        description: a succeeded job of yours
      responses:
        '200':
          description: per-angle RMSE, correlation, start/end errors; COP vs TMA; the measured lift's
            verdicts
          content:
            application/json:
              schema: {}
        '401':
          description: Unauthorized
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '404':
          description: Not Found
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '422':
          description: Unprocessable Content (errors[] names each bad field)
          content: *id001
        '429':
          description: Too Many Requests
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
  /api/v1/measurements/{measurement_id}/feasibility:
    get:
      tags:
      - measurements
      summary: Which of the model's constraints the measured lift breaks, and its objective terms
      operationId: measurement_feasibility_api_v1_measurements__measurement_id__feasibility_get
      security:
      - APIKeyHeader: []
      parameters:
      - name: measurement_id
        in: path
        required: true
        schema:
          type: string
          title: Measurement Id
      - name: job_id
        in: query
        required: false
        schema:
          anyOf:
          - type: string
            maxLength: 36
          - type: 'null'
          description: 'a succeeded job of yours: its task''s body, and its prediction''s objective terms'
          title: Job Id
        description: 'a succeeded job of yours: its task''s body, and its prediction''s objective terms'
      responses:
        '200':
          description: broken constraints (what, by how much, when) of the recorded motion on the task's
            body; objective terms on the recording and the prediction
          content:
            application/json:
              schema: {}
        '401':
          description: Unauthorized
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '404':
          description: Not Found
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '422':
          description: Unprocessable Content (errors[] names each bad field)
          content: *id001
        '429':
          description: Too Many Requests
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
  /api/v1/calibrations:
    post:
      tags:
      - calibrations
      summary: Calibrate the objective's weights to your measurements (a job on the worker pool)
      operationId: create_calibration_api_v1_calibrations_post
      security:
      - APIKeyHeader: []
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/CalibrationCreate'
      responses:
        '202':
          description: queued; Location names the calibration
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/CalibrationPublic'
        '401':
          description: Unauthorized
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '404':
          description: Not Found
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '413':
          description: Content Too Large
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '415':
          description: Unsupported Media Type
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '422':
          description: Unprocessable Content (errors[] names each bad field)
          content: *id001
        '429':
          description: Too Many Requests
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
    get:
      tags:
      - calibrations
      summary: Your calibrations, newest first (no results)
      operationId: list_calibrations_api_v1_calibrations_get
      security:
      - APIKeyHeader: []
      parameters:
      - name: limit
        in: query
        required: false
        schema:
          type: integer
          maximum: 100
          minimum: 1
          default: 20
          title: Limit
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/CalibrationsPublic'
        '401':
          description: Unauthorized
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '422':
          description: Unprocessable Content (errors[] names each bad field)
          content: *id001
  /api/v1/calibrations/{calibration_id}:
    get:
      tags:
      - calibrations
      summary: A calibration's status, progress and (once done) its result
      operationId: read_calibration_api_v1_calibrations__calibration_id__get
      security:
      - APIKeyHeader: []
      parameters:
      - name: calibration_id
        in: path
        required: true
        schema:
          type: string
          title: Calibration Id
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/CalibrationPublic'
        '401':
          description: Unauthorized
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '404':
          description: Not Found
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '422':
          description: Unprocessable Content (errors[] names each bad field)
          content: *id001
    delete:
      tags:
      - calibrations
      summary: Delete a calibration with its jobs (a running one is stopped)
      operationId: delete_calibration_api_v1_calibrations__calibration_id__delete
      security:
      - APIKeyHeader: []
      parameters:
      - name: calibration_id
        in: path
        required: true
        schema:
          type: string
          title: Calibration Id
      responses:
        '204':
          description: deleted
        '401':
          description: Unauthorized
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '404':
          description: Not Found
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '422':
          description: Unprocessable Content (errors[] names each bad field)
          content: *id001
  /api/v1/calibrations/{calibration_id}/cancel:
    post:
      tags:
      - calibrations
      summary: Cancel a queued or running calibration (its queued inner solves too)
      operationId: cancel_calibration_api_v1_calibrations__calibration_id__cancel_post
      security:
      - APIKeyHeader: []
      parameters:
      - name: calibration_id
        in: path
        required: true
        schema:
          type: string
          title: Calibration Id
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/CalibrationPublic'
        '401':
          description: Unauthorized
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '404':
          description: Not Found
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '409':
          description: Conflict
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '422':
          description: Unprocessable Content (errors[] names each bad field)
          content: *id001
        '413':
          description: Content Too Large (max_body_bytes)
          content: *id001
  /api/v1/calibrations/{calibration_id}/events:
    get:
      tags:
      - calibrations
      summary: Live progress and status as Server-Sent Events
      operationId: calibration_events_api_v1_calibrations__calibration_id__events_get
      security:
      - APIKeyHeader: []
      parameters:
      - name: calibration_id
        in: path
        required: true
        schema:
          type: string
          title: Calibration Id
      responses:
        '200':
          description: text/event-stream of `status` (the calibration, as GET) and `progress` events
          content:
            application/json:
              schema: {}
            text/event-stream:
              schema:
                type: string
        '401':
          description: Unauthorized
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '404':
          description: Not Found
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '429':
          description: Too Many Requests
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '422':
          description: Unprocessable Content (errors[] names each bad field)
          content: *id001
  /api/v1/jobs/{job_id}/redesign:
    post:
      tags:
      - jobs
      summary: 'Ask what would make the job''s task acceptable: each lever searched, each suggestion solved'
      operationId: start_redesign_api_v1_jobs__job_id__redesign_post
      security:
      - APIKeyHeader: []
      parameters:
      - name: job_id
        in: path
        required: true
        schema:
          type: string
          title: Job Id
      requestBody:
        content:
          application/json:
            schema:
              anyOf:
              - $ref: '#/components/schemas/RedesignCreate'
              - type: 'null'
              title: Body
      responses:
        '202':
          description: queued; Location names it
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/RedesignPublic'
        '200':
          description: the redesign asked for earlier (running, or done with the same levers)
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/RedesignPublic'
        '401':
          description: Unauthorized
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '404':
          description: Not Found
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '409':
          description: Conflict
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '413':
          description: Content Too Large
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '415':
          description: Unsupported Media Type
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '422':
          description: Unprocessable Content (errors[] names each bad field)
          content: *id001
        '429':
          description: Too Many Requests
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
    get:
      tags:
      - jobs
      summary: 'The job''s redesign: status, progress and (once done) its suggestions'
      operationId: read_redesign_api_v1_jobs__job_id__redesign_get
      security:
      - APIKeyHeader: []
      parameters:
      - name: job_id
        in: path
        required: true
        schema:
          type: string
          title: Job Id
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/RedesignPublic'
        '401':
          description: Unauthorized
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '404':
          description: Not Found
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '422':
          description: Unprocessable Content (errors[] names each bad field)
          content: *id001
  /api/v1/jobs/{job_id}/redesign/cancel:
    post:
      tags:
      - jobs
      summary: Stop the job's redesign (its queued solves too)
      operationId: cancel_redesign_api_v1_jobs__job_id__redesign_cancel_post
      security:
      - APIKeyHeader: []
      parameters:
      - name: job_id
        in: path
        required: true
        schema:
          type: string
          title: Job Id
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/RedesignPublic'
        '401':
          description: Unauthorized
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '404':
          description: Not Found
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '409':
          description: Conflict
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '422':
          description: Unprocessable Content (errors[] names each bad field)
          content: *id001
        '413':
          description: Content Too Large (max_body_bytes)
          content: *id001
  /api/v1/jobs/{job_id}/redesign/events:
    get:
      tags:
      - jobs
      summary: The redesign's progress and status as Server-Sent Events
      operationId: redesign_events_api_v1_jobs__job_id__redesign_events_get
      security:
      - APIKeyHeader: []
      parameters:
      - name: job_id
        in: path
        required: true
        schema:
          type: string
          title: Job Id
      responses:
        '200':
          description: text/event-stream of `status` (the redesign, as GET) and `progress` events
          content:
            application/json:
              schema: {}
            text/event-stream:
              schema:
                type: string
        '401':
          description: Unauthorized
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '404':
          description: Not Found
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '429':
          description: Too Many Requests
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '422':
          description: Unprocessable Content (errors[] names each bad field)
          content: *id001
components:
  schemas:
    Analysis:
      properties:
        overall:
          anyOf:
          - $ref: '#/components/schemas/Overall'
          - type: 'null'
        niosh:
          anyOf:
          - $ref: '#/components/schemas/Niosh'
          - type: 'null'
        low_back:
          anyOf:
          - $ref: '#/components/schemas/LowBack'
          - type: 'null'
        balance:
          anyOf:
          - $ref: '#/components/schemas/Balance'
          - type: 'null'
        joint_load:
          anyOf:
          - additionalProperties: true
            type: object
          - type: 'null'
          title: Joint Load
        capable:
          anyOf:
          - $ref: '#/components/schemas/Capable'
          - type: 'null'
        summary:
          anyOf:
          - additionalProperties: true
            type: object
          - type: 'null'
          title: Summary
          description: a table row's numbers (compare, sweeps)
        verdicts:
          anyOf:
          - items:
              type: string
            type: array
          - type: 'null'
          title: Verdicts
        redesign:
          anyOf:
          - items:
              $ref: '#/components/schemas/RedesignItem'
            type: array
          - type: 'null'
          title: Redesign
          description: changes to the task, each re-solved, that make the verdict acceptable (or caution);
            docs/workplace.md
      additionalProperties: true
      type: object
      title: Analysis
    Balance:
      properties:
        margin_m:
          items:
            type: number
          type: array
          title: Margin M
          description: distance of the TMA to the nearer of heel/toe; negative outside
        min_margin_m:
          type: number
          title: Min Margin M
        cop_margin_m:
          anyOf:
          - items:
              type: number
            type: array
          - type: 'null'
          title: Cop Margin M
          description: distance of the centre of pressure of body and box to the nearer of heel/toe; negative
            outside
        min_cop_margin_m:
          anyOf:
          - type: number
          - type: 'null'
          title: Min Cop Margin M
        cop_x_m:
          anyOf:
          - items:
              type: number
            type: array
          - type: 'null'
          title: Cop X M
          description: centre of pressure of body and box, x in the ankle frame (m)
        verdict:
          anyOf:
          - type: string
          - type: 'null'
          title: Verdict
          description: the seed TMA (body without the box) against heel and toe; not a balance verdict
        cop_verdict:
          anyOf:
          - type: string
          - type: 'null'
          title: Cop Verdict
          description: 'balance: the centre of pressure of body and box against heel and toe'
      additionalProperties: true
      type: object
      required:
      - margin_m
      - min_margin_m
      title: Balance
    BodyRow:
      properties:
        name:
          type: string
          title: Name
        mass:
          type: number
          title: Mass
          description: kg
        inertia:
          type: number
          title: Inertia
          description: kg·m² about the body's own COM
        length:
          type: number
          title: Length
          description: m
        com:
          anyOf:
          - type: number
          - type: 'null'
          title: Com
          description: m from the chain-proximal joint
      additionalProperties: true
      type: object
      required:
      - name
      - mass
      - inertia
      - length
      title: BodyRow
    Box:
      properties:
        depth:
          type: number
          maximum: 1.5
          exclusiveMinimum: 0.0
          title: Depth
          description: m, along x
        height:
          type: number
          maximum: 1.5
          exclusiveMinimum: 0.0
          title: Height
          description: m, along y
        mass:
          type: number
          maximum: 60.0
          minimum: 0.0
          title: Mass
          description: kg
      additionalProperties: false
      type: object
      required:
      - depth
      - height
      - mass
      title: Box
    CalibrationCreate:
      properties:
        measurement_ids:
          items:
            type: string
            maxLength: 36
          type: array
          maxItems: 50
          minItems: 1
          title: Measurement Ids
          description: 'your measurements, one trial each (its task: extract_task)'
        free:
          items:
            type: string
            enum:
            - ankle_torque
            - dynamic_effort
            - joint_acceleration
            - neutral_posture
            - joint_limits
            - placement_posture
            - low_back
          type: array
          minItems: 1
          title: Free
          description: the terms whose log10-weights are fitted
          default:
          - placement_posture
          - joint_limits
          - joint_acceleration
        fixed:
          additionalProperties:
            type: number
            maximum: 1000.0
            exclusiveMinimum: 0.0
          propertyNames:
            enum:
            - ankle_torque
            - dynamic_effort
            - joint_acceleration
            - neutral_posture
            - joint_limits
            - placement_posture
            - low_back
          type: object
          title: Fixed
          description: the terms held at these weights
          default:
            dynamic_effort: 1.0
        start_log10:
          additionalProperties:
            type: number
            maximum: 10.0
            minimum: -10.0
          propertyNames:
            enum:
            - ankle_torque
            - dynamic_effort
            - joint_acceleration
            - neutral_posture
            - joint_limits
            - placement_posture
            - low_back
          type: object
          title: Start Log10
          description: 'log10 start of free terms (default {''ankle_torque'': -3.0, ''neutral_posture'':
            -3.0, ''placement_posture'': 0.7781512503836436, ''joint_limits'': -0.5228787452803376, ''joint_acceleration'':
            -3.0}; a free term not there needs one)'
          default: {}
        max_evals:
          type: integer
          maximum: 500.0
          minimum: 1.0
          title: Max Evals
          description: 'loss evaluations of the fit (each: one solve per trial)'
          default: 40
        folds:
          type: boolean
          title: Folds
          description: 'also cross-validate: leave one subject out (one trial out where all trials are
            of one subject), each fold fitted from cold'
          default: false
        name:
          anyOf:
          - type: string
            maxLength: 200
          - type: 'null'
          title: Name
      additionalProperties: false
      type: object
      required:
      - measurement_ids
      title: CalibrationCreate
      description: What to fit (liftsim.calibrate.calibrate's arguments; docs/measurements.md, "Calibration").
    CalibrationObjective:
      properties:
        calibration:
          type: string
          maxLength: 200
          minLength: 1
          title: Calibration
        used:
          anyOf:
          - $ref: '#/components/schemas/CalibrationUsed'
          - type: 'null'
          description: filled in by the API; a request's own is replaced
      additionalProperties: false
      type: object
      required:
      - calibration
      title: CalibrationObjective
      description: 'One of your calibrations by name or id (docs/calibration.md, "Using a calibration"):
        the

        task is solved with its weights, and the result names it with its held-out figure.'
    CalibrationPublic:
      properties:
        id:
          type: string
          title: Id
        name:
          anyOf:
          - type: string
          - type: 'null'
          title: Name
        status:
          $ref: '#/components/schemas/JobStatus'
          description: its driver job's status
        progress:
          anyOf:
          - additionalProperties: true
            type: object
          - type: 'null'
          title: Progress
          description: 'after every evaluation: phase, evaluations_done / evaluations_max, loss_deg, best_loss_deg
            and best_weights (of the phase), failed trials, elapsed_s, eta_s'
        error:
          anyOf:
          - type: string
          - type: 'null'
          title: Error
        created_at:
          type: string
          title: Created At
        started_at:
          anyOf:
          - type: string
          - type: 'null'
          title: Started At
        finished_at:
          anyOf:
          - type: string
          - type: 'null'
          title: Finished At
        attempts:
          type: integer
          title: Attempts
          description: 'claims of its driver (more than 1: taken up again after a worker was lost)'
        spec:
          additionalProperties: true
          type: object
          title: Spec
          description: the request, with each trial's name
        result:
          anyOf:
          - additionalProperties: true
            type: object
          - type: 'null'
          title: Result
          description: 'once succeeded: fit (weights, log10_weights, loss_deg, held_out, default_better,
            verdict, history, errors_at_best, failures with failed_at_best by name, walks, inner_solves),
            folds (null without), trials, inner_jobs (made; deleted once the calibration succeeded)'
        held_out:
          anyOf:
          - additionalProperties: true
            type: object
          - type: 'null'
          title: Held Out
          description: 'once succeeded: the fit''s held-out error next to the default''s on the same trials
            (held_out_deg, default_held_out_deg, scheme), default_better (true: the default predicts the
            held-out trials as well or better, and this calibration is no improvement) and message'
        links:
          additionalProperties:
            type: string
          type: object
          title: Links
      type: object
      required:
      - id
      - status
      - created_at
      - attempts
      - spec
      - links
      title: CalibrationPublic
    CalibrationUsed:
      properties:
        id:
          type: string
          title: Id
        name:
          anyOf:
          - type: string
          - type: 'null'
          title: Name
        weights:
          additionalProperties:
            type: number
            maximum: 1000.0
            minimum: 0.0
          propertyNames:
            enum:
            - ankle_torque
            - dynamic_effort
            - joint_acceleration
            - neutral_posture
            - joint_limits
            - placement_posture
            - low_back
          type: object
          title: Weights
        held_out_deg:
          anyOf:
          - type: number
          - type: 'null'
          title: Held Out Deg
        default_held_out_deg:
          anyOf:
          - type: number
          - type: 'null'
          title: Default Held Out Deg
        default_better:
          anyOf:
          - type: boolean
          - type: 'null'
          title: Default Better
        scheme:
          anyOf:
          - type: string
          - type: 'null'
          title: Scheme
      additionalProperties: false
      type: object
      required:
      - id
      - weights
      title: CalibrationUsed
      description: 'What the API found for a calibration named in a task (api/calibration_ref.py): the

        calibration''s weights and its held-out figure; set by the API, never taken from a request.'
    CalibrationsPublic:
      properties:
        data:
          items:
            $ref: '#/components/schemas/CalibrationPublic'
          type: array
          title: Data
        count:
          type: integer
          title: Count
      type: object
      required:
      - data
      - count
      title: CalibrationsPublic
    Capable:
      properties:
        men:
          $ref: '#/components/schemas/CapableGroup'
        women:
          $ref: '#/components/schemas/CapableGroup'
        subject:
          anyOf:
          - $ref: '#/components/schemas/CapableSubject'
          - type: 'null'
        source:
          anyOf:
          - type: string
          - type: 'null'
          title: Source
      additionalProperties: true
      type: object
      required:
      - men
      - women
      title: Capable
      description: 'Percent capable (analysis/capable.py): the active torque against the population''s
        normal

        distribution of strength at each posture and velocity.'
    CapableGroup:
      properties:
        percent:
          type: number
          title: Percent
          description: '% capable at the worst joint and time'
        joint:
          type: string
          title: Joint
          description: the joint where the fewest are strong enough
        t_s:
          type: number
          title: T S
          description: s, when
        per_joint:
          additionalProperties:
            type: number
          type: object
          title: Per Joint
          description: joint → % capable at that joint's worst time
      additionalProperties: true
      type: object
      required:
      - percent
      - joint
      - t_s
      - per_joint
      title: CapableGroup
      description: The share of one sex of the working population strong enough for the predicted motion.
    CapableSubject:
      properties:
        sex:
          type: string
          enum:
          - female
          - male
          title: Sex
        strength_percentile:
          type: number
          title: Strength Percentile
        peak_share:
          type: number
          title: Peak Share
          description: largest required active torque over this subject's strength; > 1 is beyond it
        joint:
          type: string
          title: Joint
        side:
          type: string
          enum:
          - flexion
          - extension
          title: Side
        t_s:
          type: number
          title: T S
        per_joint:
          additionalProperties:
            type: number
          type: object
          title: Per Joint
      additionalProperties: true
      type: object
      required:
      - sex
      - strength_percentile
      - peak_share
      - joint
      - side
      - t_s
      - per_joint
      title: CapableSubject
    CollocationTranscription:
      properties:
        kind:
          type: string
          const: collocation
          title: Kind
        n_nodes:
          type: integer
          maximum: 200.0
          minimum: 10.0
          title: N Nodes
          default: 60
      additionalProperties: false
      type: object
      required:
      - kind
      title: CollocationTranscription
      description: Direct collocation on a uniform grid (an addition to the seed).
    CompareSceneLink:
      properties:
        scene:
          type: string
          title: Scene
          description: compare-scene.viser URL with a token for this job and this ghost only (1 h)
        viewer:
          type: string
          title: Viewer
          description: viser's client playing that scene (/viser/?playbackPath=...)
      type: object
      required:
      - scene
      - viewer
      title: CompareSceneLink
    Ergonomics:
      properties:
        frequency_per_min:
          type: number
          maximum: 20.0
          minimum: 0.0
          title: Frequency Per Min
          default: 0.2
        work_duration_h:
          type: number
          maximum: 8.0
          exclusiveMinimum: 0.0
          title: Work Duration H
          default: 1.0
        coupling:
          type: string
          enum:
          - good
          - fair
          - poor
          title: Coupling
          default: good
        asymmetry_deg:
          type: number
          maximum: 180.0
          minimum: 0.0
          title: Asymmetry Deg
          default: 0.0
      additionalProperties: false
      type: object
      title: Ergonomics
      description: NIOSH task inputs (Waters et al. 1993).
    ExplicitSubject:
      properties:
        segments:
          additionalProperties:
            $ref: '#/components/schemas/SegmentSpec'
          propertyNames:
            enum:
            - shank
            - thigh
            - trunk
            - upper_arm
            - forearm
            - head
          type: object
          title: Segments
        heel_x:
          anyOf:
          - type: number
            exclusiveMaximum: 0.0
            minimum: -0.2
            description: 'm, < 0: behind the ankle'
          - type: 'null'
          title: Heel X
        toe_x:
          anyOf:
          - type: number
            maximum: 0.4
            exclusiveMinimum: 0.0
            description: 'm, > 0: ahead of the ankle'
          - type: 'null'
          title: Toe X
        sex:
          anyOf:
          - type: string
            enum:
            - female
            - male
          - type: 'null'
          title: Sex
          description: '"female" or "male": whose strength the subject has (model/strength.py). Default
            "female", the sex with less strength, so that a lift within her strength is within most workers''.'
        strength_percentile:
          type: number
          maximum: 99.0
          minimum: 1.0
          title: Strength Percentile
          description: 'The subject''s strength percentile within their sex (1-99, default 50): strength
            = mean + z·SD of the population''s normal distribution at each posture.'
          default: 50.0
      additionalProperties: false
      type: object
      required:
      - segments
      title: ExplicitSubject
      description: An explicit segment table (same columns as the seed's Table 3).
    Frame:
      properties:
        t:
          type: number
          maximum: 10.0
          exclusiveMinimum: 0.0
          title: T
          description: s after lift-off
        angles:
          additionalProperties:
            type: number
            maximum: 180.0
            minimum: -180.0
            description: deg, flexion positive
          propertyNames:
            enum:
            - ankle
            - knee
            - hip
            - shoulder
            - elbow
          type: object
          minProperties: 1
          title: Angles
      additionalProperties: false
      type: object
      required:
      - t
      - angles
      title: Frame
      description: A posture observed at a known time during the lift (e.g. a video frame).
    Grip:
      properties:
        x:
          type: number
          maximum: 0.5
          minimum: -0.5
          title: X
          description: m, box centre ahead of the wrist
        y:
          type: number
          maximum: 0.5
          minimum: -0.5
          title: Y
          description: m, box centre above the wrist
      additionalProperties: false
      type: object
      required:
      - x
      - y
      title: Grip
      description: 'Where the box sits relative to the hands: its centre relative to the wrist (m).'
    Health:
      properties:
        status:
          type: string
          const: ok
          title: Status
        database:
          type: string
          const: ok
          title: Database
      type: object
      required:
      - status
      - database
      title: Health
    JobPublic:
      properties:
        id:
          type: string
          title: Id
        status:
          $ref: '#/components/schemas/JobStatus'
        progress:
          anyOf:
          - additionalProperties: true
            type: object
          - type: 'null'
          title: Progress
          description: 'latest Ipopt iteration: {iteration, objective, inf_pr}'
        error:
          anyOf:
          - type: string
          - type: 'null'
          title: Error
        created_at:
          type: string
          title: Created At
        started_at:
          anyOf:
          - type: string
          - type: 'null'
          title: Started At
        finished_at:
          anyOf:
          - type: string
          - type: 'null'
          title: Finished At
        attempts:
          type: integer
          title: Attempts
        max_attempts:
          type: integer
          title: Max Attempts
        task:
          additionalProperties: true
          type: object
          title: Task
          description: the normalised task (defaults filled in)
        sweep_id:
          anyOf:
          - type: string
          - type: 'null'
          title: Sweep Id
        redesign_of:
          anyOf:
          - type: string
          - type: 'null'
          title: Redesign Of
          description: 'a redesign''s suggestion: the job redesigned (GET /jobs/{redesign_of}/redesign)'
        idempotency_key:
          anyOf:
          - type: string
          - type: 'null'
          title: Idempotency Key
        has_result:
          type: boolean
          title: Has Result
          description: true once GET .../result answers 200
        has_scene:
          type: boolean
          title: Has Scene
          description: true once GET .../scene.viser answers 200 (links.viewer then plays it)
          default: false
        links:
          additionalProperties:
            type: string
          type: object
          title: Links
          description: 'self, result, events, cancel; scene: signed URL usable without headers (1 h);
            viewer: viser''s client playing that scene (/viser/?playbackPath=...)'
      type: object
      required:
      - id
      - status
      - created_at
      - attempts
      - max_attempts
      - task
      - has_result
      - links
      title: JobPublic
    JobStatus:
      type: string
      enum:
      - queued
      - running
      - succeeded
      - failed
      - cancelled
      title: JobStatus
    JobsPublic:
      properties:
        data:
          items:
            $ref: '#/components/schemas/JobPublic'
          type: array
          title: Data
        count:
          type: integer
          title: Count
          description: jobs matching the filter (all pages)
        next_cursor:
          anyOf:
          - type: string
          - type: 'null'
          title: Next Cursor
          description: pass as ?cursor= for the next page; null on the last page
      type: object
      required:
      - data
      - count
      title: JobsPublic
    JointSeries:
      properties:
        ankle:
          items:
            type: number
          type: array
          title: Ankle
        knee:
          items:
            type: number
          type: array
          title: Knee
        hip:
          items:
            type: number
          type: array
          title: Hip
        shoulder:
          items:
            type: number
          type: array
          title: Shoulder
        elbow:
          items:
            type: number
          type: array
          title: Elbow
      additionalProperties: true
      type: object
      required:
      - ankle
      - knee
      - hip
      - shoulder
      - elbow
      title: JointSeries
      description: One list per sample for each joint of q = (ankle, knee, hip, shoulder, elbow).
    LowBack:
      properties:
        moment_Nm:
          items:
            type: number
          type: array
          title: Moment Nm
        compression_N:
          items:
            type: number
          type: array
          title: Compression N
        peak_compression_N:
          type: number
          title: Peak Compression N
        action_limit_N:
          type: number
          title: Action Limit N
        max_limit_N:
          type: number
          title: Max Limit N
        site:
          type: string
          title: Site
        dynamic_vs_static_note:
          anyOf:
          - type: string
          - type: 'null'
          title: Dynamic Vs Static Note
          description: why the dynamic and the static compression differ, in words
      additionalProperties: true
      type: object
      required:
      - moment_Nm
      - compression_N
      - peak_compression_N
      - action_limit_N
      - max_limit_N
      - site
      title: LowBack
    MeasurementPublic:
      properties:
        id:
          type: string
          title: Id
        name:
          type: string
          title: Name
        source:
          anyOf:
          - type: string
          - type: 'null'
          title: Source
          description: where the recording comes from (the file's own `source`)
        source_format:
          type: string
          enum:
          - json
          - csv
          - trc
          - mot
          - sto
          - c3d
          title: Source Format
        created_at:
          type: string
          title: Created At
        n_samples:
          type: integer
          title: N Samples
        duration_s:
          type: number
          title: Duration S
          description: last sample time less the first
        t_span_s:
          items:
            type: number
          type: array
          title: T Span S
          description: '[first, last] sample time'
        kinematics:
          type: string
          enum:
          - points
          - body_angle_deg
          - joint_angles_deg
          title: Kinematics
        has_box_com:
          type: boolean
          title: Has Box Com
        has_force_plate:
          type: boolean
          title: Has Force Plate
        subject:
          additionalProperties: true
          type: object
          title: Subject
        box:
          anyOf:
          - additionalProperties: true
            type: object
          - type: 'null'
          title: Box
        lift_phase:
          anyOf:
          - additionalProperties: true
            type: object
          - type: 'null'
          title: Lift Phase
          description: box lift-off to placement (null when not found)
        task:
          anyOf:
          - additionalProperties: true
            type: object
          - type: 'null'
          title: Task
          description: the LiftSim task of the lift phase (null when it cannot be made)
        task_error:
          anyOf:
          - type: string
          - type: 'null'
          title: Task Error
          description: why there is no task (e.g. box dimensions missing)
        links:
          additionalProperties:
            type: string
          type: object
          title: Links
      type: object
      required:
      - id
      - name
      - source_format
      - created_at
      - n_samples
      - duration_s
      - t_span_s
      - kinematics
      - has_box_com
      - has_force_plate
      - subject
      - links
      title: MeasurementPublic
    MeasurementsPublic:
      properties:
        data:
          items:
            $ref: '#/components/schemas/MeasurementPublic'
          type: array
          title: Data
        count:
          type: integer
          title: Count
      type: object
      required:
      - data
      - count
      title: MeasurementsPublic
    ModelInfo:
      properties:
        gravity:
          type: number
          title: Gravity
          description: m/s²
        bodies:
          items:
            $ref: '#/components/schemas/BodyRow'
          type: array
          title: Bodies
          description: every massive body; the box is not in this list
        box_mass:
          type: number
          title: Box Mass
          description: kg
        heel_x:
          type: number
          title: Heel X
          description: m, ankle frame
        toe_x:
          type: number
          title: Toe X
          description: m, ankle frame
        ankle_height:
          anyOf:
          - type: number
          - type: 'null'
          title: Ankle Height
          description: m above the floor
        joint_ranges_deg:
          anyOf:
          - additionalProperties:
              prefixItems:
              - type: number
              - type: number
              type: array
              maxItems: 2
              minItems: 2
            type: object
          - type: 'null'
          title: Joint Ranges Deg
        joint_torque_limits_Nm:
          anyOf:
          - additionalProperties:
              prefixItems:
              - type: number
              - type: number
              type: array
              maxItems: 2
              minItems: 2
            type: object
          - type: 'null'
          title: Joint Torque Limits Nm
      additionalProperties: true
      type: object
      required:
      - gravity
      - bodies
      - box_mass
      - heel_x
      - toe_x
      title: ModelInfo
    Niosh:
      properties:
        origin:
          $ref: '#/components/schemas/NioshEnd'
        destination:
          $ref: '#/components/schemas/NioshEnd'
        D_cm:
          type: number
          title: D Cm
        load_kg:
          type: number
          title: Load Kg
        LI:
          anyOf:
          - type: number
          - type: 'null'
          title: Li
          description: load / the smaller RWL; null when the RWL is 0
      additionalProperties: true
      type: object
      required:
      - origin
      - destination
      - D_cm
      - load_kg
      - LI
      title: Niosh
      description: Revised NIOSH Lifting Equation (Waters et al. 1993) with H, V from the predicted wrist
        path.
    NioshEnd:
      properties:
        H_cm:
          type: number
          title: H Cm
        V_cm:
          type: number
          title: V Cm
        HM:
          type: number
          title: Hm
        VM:
          type: number
          title: Vm
        DM:
          type: number
          title: Dm
        AM:
          type: number
          title: Am
        FM:
          type: number
          title: Fm
        CM:
          type: number
          title: Cm
        RWL_kg:
          type: number
          title: Rwl Kg
      additionalProperties: true
      type: object
      required:
      - H_cm
      - V_cm
      - HM
      - VM
      - DM
      - AM
      - FM
      - CM
      - RWL_kg
      title: NioshEnd
    Nodes:
      properties:
        t:
          items:
            type: number
          type: array
          title: T
        joint_angles_deg:
          $ref: '#/components/schemas/JointSeries'
        joint_torques_Nm:
          $ref: '#/components/schemas/JointSeries'
      additionalProperties: true
      type: object
      required:
      - t
      - joint_angles_deg
      - joint_torques_Nm
      title: Nodes
      description: The optimisation's own time sequences.
    Overall:
      properties:
        level:
          type: string
          enum:
          - ok
          - warn
          - high
          - bad
          title: Level
          description: 'ok, warn, high, bad: green, amber, orange, red'
        headline:
          type: string
          title: Headline
        reasons:
          items:
            $ref: '#/components/schemas/Reason'
          type: array
          title: Reasons
          description: worst first; ties in the order solver, niosh, low_back, strength, balance
      additionalProperties: true
      type: object
      required:
      - level
      - headline
      - reasons
      title: Overall
      description: 'The verdict on the task, read first: the worst level of its reasons (analysis/overall.py).'
    PaperTranscription:
      properties:
        kind:
          type: string
          const: paper
          title: Kind
          default: paper
        limit_checks:
          type: string
          enum:
          - adaptive
          - nodes
          - dense
          title: Limit Checks
          description: 'Where torque limits, ranges of motion and box-body collision are enforced. "adaptive"
            (default): at the 10 time sequences, then on every sample of the dense trajectory: the solution
            is checked there and re-solved, warm, with the violated times added as constraints (at most
            a few rounds). "nodes" (the seed preset, as in the seed): at the 10 time sequences only. "dense":
            also at 3 fixed check times inside each interval between sequences (27 more).'
          default: adaptive
      additionalProperties: false
      type: object
      title: PaperTranscription
      description: 'Seed section 3: 5 spline control points per joint, 10 time sequences, 75 variables.'
    Point:
      properties:
        x:
          type: number
          maximum: 3.0
          minimum: -3.0
          title: X
          description: m, ankle frame, +x towards the box
        y:
          type: number
          maximum: 3.0
          minimum: -3.0
          title: Y
          description: m, ankle frame, +y up
      additionalProperties: false
      type: object
      required:
      - x
      - y
      title: Point
    PostureAdjustment:
      properties:
        t_s:
          type: number
          title: T S
          description: 's: when the posture was observed'
        angles_deg:
          additionalProperties:
            type: number
          type: object
          title: Angles Deg
          description: per observed joint, the solved angle minus the observed one, deg
        hands_cm:
          anyOf:
          - type: number
          - type: 'null'
          title: Hands Cm
          description: 'start and end: how far the observed angles put the wrist from its target, cm'
        hands_moved_cm:
          anyOf:
          - type: number
          - type: 'null'
          title: Hands Moved Cm
          description: 'start and end: how far the wrist target was moved to where the observed angles
            reach, cm (at most 3)'
      additionalProperties: true
      type: object
      required:
      - t_s
      - angles_deg
      title: PostureAdjustment
    Postures:
      properties:
        start:
          additionalProperties:
            type: number
            maximum: 180.0
            minimum: -180.0
            description: deg, flexion positive
          propertyNames:
            enum:
            - ankle
            - knee
            - hip
            - shoulder
            - elbow
          type: object
          title: Start
        end:
          additionalProperties:
            type: number
            maximum: 180.0
            minimum: -180.0
            description: deg, flexion positive
          propertyNames:
            enum:
            - ankle
            - knee
            - hip
            - shoulder
            - elbow
          type: object
          title: End
        during:
          items:
            $ref: '#/components/schemas/Frame'
          type: array
          maxItems: 3
          title: During
        tolerance_deg:
          type: number
          maximum: 30.0
          minimum: 0.01
          title: Tolerance Deg
          default: 5.0
      additionalProperties: false
      type: object
      title: Postures
      description: 'Observed joint angles: at t = 0 (`start`), t = duration (`end`) and at known times

        between (`during`); any subset of the five joints in each. Observations, not exact: each

        angle is matched as closely as the body, the wrist targets, the surfaces and balance allow,

        and moved by at most `tolerance_deg` (problem/observed.py, docs/postures.md).'
    PosturesAdjusted:
      properties:
        start:
          anyOf:
          - $ref: '#/components/schemas/PostureAdjustment'
          - type: 'null'
        end:
          anyOf:
          - $ref: '#/components/schemas/PostureAdjustment'
          - type: 'null'
        during:
          items:
            $ref: '#/components/schemas/PostureAdjustment'
          type: array
          title: During
        max_deg:
          type: number
          title: Max Deg
          description: the largest |moved| angle, deg
        matched:
          type: boolean
          title: Matched
          description: 'false: no motion held them within tolerance_deg; the prediction without them'
        tolerance_deg:
          type: number
          title: Tolerance Deg
        band_deg:
          anyOf:
          - type: number
          - type: 'null'
          title: Band Deg
          description: 'how near its projection each observed angle was held (null: the tolerance alone)'
      additionalProperties: true
      type: object
      required:
      - max_deg
      - matched
      - tolerance_deg
      - band_deg
      title: PosturesAdjusted
      description: What the solve moved of the task's observed postures (docs/postures.md).
    Reason:
      properties:
        topic:
          type: string
          enum:
          - solver
          - niosh
          - low_back
          - strength
          - balance
          title: Topic
        level:
          type: string
          enum:
          - ok
          - warn
          - high
          - bad
          title: Level
        text:
          type: string
          title: Text
      additionalProperties: true
      type: object
      required:
      - topic
      - level
      - text
      title: Reason
    RedesignCreate:
      properties:
        levers:
          items:
            type: string
            enum:
            - box.mass
            - start.x
            - end.x
            - start.y
            - end.y
            - duration
          type: array
          maxItems: 6
          minItems: 1
          title: Levers
          description: 'the levers to search, each on its own (default: all six)'
          default:
          - box.mass
          - start.x
          - end.x
          - start.y
          - end.y
          - duration
      additionalProperties: false
      type: object
      title: RedesignCreate
    RedesignItem:
      properties:
        field:
          type: string
          title: Field
          description: a dotted task path, e.g. "box.mass" or "end.x"
        value:
          type: number
          title: Value
          description: the changed value, in the task's units
        level:
          type: string
          enum:
          - ok
          - warn
          - high
          - bad
          title: Level
          description: the verdict level of the re-solved task
        job:
          anyOf:
          - type: string
          - type: 'null'
          title: Job
          description: 'the stored job that solved it (the CLI: none)'
      additionalProperties: true
      type: object
      required:
      - field
      - value
      - level
      title: RedesignItem
    RedesignPublic:
      properties:
        id:
          type: string
          title: Id
        job_id:
          type: string
          title: Job Id
          description: the job redesigned
        status:
          $ref: '#/components/schemas/JobStatus'
        progress:
          anyOf:
          - additionalProperties: true
            type: object
          - type: 'null'
          title: Progress
          description: 'after each solve: phase, solves_done, solves_max (the most the search runs), lever,
            elapsed_s'
        error:
          anyOf:
          - type: string
          - type: 'null'
          title: Error
        created_at:
          type: string
          title: Created At
        started_at:
          anyOf:
          - type: string
          - type: 'null'
          title: Started At
        finished_at:
          anyOf:
          - type: string
          - type: 'null'
          title: Finished At
        levers:
          items:
            type: string
          type: array
          title: Levers
        planned_solves:
          type: integer
          title: Planned Solves
          description: the most solves the search runs (what the solve budget counts)
        suggestions:
          anyOf:
          - items:
              $ref: '#/components/schemas/Suggestion'
            type: array
          - type: 'null'
          title: Suggestions
          description: 'once succeeded: per lever that reaches acceptable (or caution), the smallest change'
        text:
          anyOf:
          - type: string
          - type: 'null'
          title: Text
          description: 'once succeeded: the verdict sentence ("acceptable at ≤ 9.5 kg, or with the bench
            12 cm closer, ...")'
        links:
          additionalProperties:
            type: string
          type: object
          title: Links
      type: object
      required:
      - id
      - job_id
      - status
      - created_at
      - levers
      - planned_solves
      - links
      title: RedesignPublic
    Result:
      properties:
        task:
          additionalProperties: true
          type: object
          title: Task
          description: the normalised task that was solved (defaults filled in)
        model:
          $ref: '#/components/schemas/ModelInfo'
        solver:
          $ref: '#/components/schemas/SolverInfo'
        trajectory:
          $ref: '#/components/schemas/Trajectory'
        nodes:
          $ref: '#/components/schemas/Nodes'
        analysis:
          $ref: '#/components/schemas/Analysis'
        postures_adjusted:
          anyOf:
          - $ref: '#/components/schemas/PosturesAdjusted'
          - type: 'null'
          description: with observed postures (task `postures`)
      additionalProperties: true
      type: object
      required:
      - task
      - model
      - solver
      - trajectory
      - nodes
      - analysis
      title: Result
      description: A solved (or failed) lift; docs/contract.md, "Result".
    ScaledSubject:
      properties:
        stature_m:
          type: number
          maximum: 2.2
          minimum: 1.2
          title: Stature M
        mass_kg:
          type: number
          maximum: 160.0
          minimum: 30.0
          title: Mass Kg
        table:
          type: string
          enum:
          - de_leva_1996
          - winter_2009
          title: Table
          default: de_leva_1996
        segments_m:
          anyOf:
          - additionalProperties:
              type: number
              maximum: 1.0
              minimum: 0.1
            propertyNames:
              enum:
              - shank
              - thigh
              - trunk
              - upper_arm
              - forearm
            type: object
          - type: 'null'
          title: Segments M
          description: Measured segment lengths (m) overriding the table's; masses stay scaled from mass_kg,
            COM positions and radii of gyration are the table's fractions of the given length.
        sex:
          anyOf:
          - type: string
            enum:
            - female
            - male
          - type: 'null'
          title: Sex
          description: '"female" or "male": whose strength the subject has (model/strength.py). Default
            "female", the sex with less strength, so that a lift within her strength is within most workers''.'
        strength_percentile:
          type: number
          maximum: 99.0
          minimum: 1.0
          title: Strength Percentile
          description: 'The subject''s strength percentile within their sex (1-99, default 50): strength
            = mean + z·SD of the population''s normal distribution at each posture.'
          default: 50.0
      additionalProperties: false
      type: object
      required:
      - stature_m
      - mass_kg
      title: ScaledSubject
      description: A person scaled from stature and body mass by a published segment table.
    SegmentSpec:
      properties:
        length:
          type: number
          maximum: 1.0
          minimum: 0.05
          title: Length
          description: m
        mass:
          type: number
          maximum: 100.0
          minimum: 0.5
          title: Mass
          description: kg
        com:
          type: number
          maximum: 1.0
          minimum: 0.0
          title: Com
          description: m from the segment's chain-proximal joint
        inertia:
          type: number
          maximum: 10.0
          minimum: 0.001
          title: Inertia
          description: kg m², about the segment's COM
      additionalProperties: false
      type: object
      required:
      - length
      - mass
      - com
      - inertia
      title: SegmentSpec
    SolverInfo:
      properties:
        success:
          type: boolean
          title: Success
        status:
          type: string
          title: Status
        iterations:
          type: integer
          title: Iterations
        solve_time_s:
          type: number
          title: Solve Time S
        build_time_s:
          type: number
          title: Build Time S
        objective:
          anyOf:
          - type: number
          - type: 'null'
          title: Objective
        n_variables:
          type: integer
          title: N Variables
        structure_key:
          anyOf:
          - type: string
          - type: 'null'
          title: Structure Key
          description: which compiled solver, e.g. "paper/10/weighted"
        constraint_violation:
          anyOf:
          - type: number
          - type: 'null'
          title: Constraint Violation
        active_limits:
          anyOf:
          - items:
              additionalProperties: true
              type: object
            type: array
          - type: 'null'
          title: Active Limits
        outcome:
          anyOf:
          - type: string
            enum:
            - solved
            - impossible
            - not_found
          - type: 'null'
          title: Outcome
          description: '"solved"; "impossible": a bound that needs no motion fails (solver.reason says
            which, in workplace words); "not_found": no motion found though none is ruled out (docs/workplace.md,
            "Outcomes")'
        reason:
          anyOf:
          - type: string
          - type: 'null'
          title: Reason
          description: why an impossible or not_found solve has no motion
      additionalProperties: true
      type: object
      required:
      - success
      - status
      - iterations
      - solve_time_s
      - build_time_s
      - objective
      - n_variables
      title: SolverInfo
    Suggestion:
      properties:
        field:
          type: string
          title: Field
          description: the task field changed, a dotted path ("box.mass", "end.x", ...)
        value:
          type: number
          title: Value
          description: its new value, in the task's units
        level:
          type: string
          enum:
          - ok
          - warn
          - high
          - bad
          title: Level
          description: the verdict of that changed task, solved cold
        target:
          type: string
          enum:
          - ok
          - warn
          title: Target
          description: 'what the lever aimed at: "warn" where acceptable is out of reach along it'
        job:
          anyOf:
          - type: string
          - type: 'null'
          title: Job
          description: the job that solved the changed task (open it as any job); null once that job was
            deleted
        solves:
          type: integer
          title: Solves
          description: solves this lever took
        exact:
          type: boolean
          title: Exact
          description: 'true: the smallest step on the lever''s grid (the bisection closed)'
      type: object
      required:
      - field
      - value
      - level
      - target
      - job
      - solves
      - exact
      title: Suggestion
    SurfaceSpec:
      properties:
        kind:
          type: string
          enum:
          - bench
          - shelf
          title: Kind
        top_m:
          type: number
          maximum: 2.5
          minimum: 0.0
          title: Top M
          description: m, top above the floor
        edge_m:
          type: number
          maximum: 3.0
          minimum: -1.0
          title: Edge M
          description: m, the near edge's horizontal distance forward of the ankle
        thickness_m:
          type: number
          maximum: 0.3
          minimum: 0.005
          title: Thickness M
          description: m, a shelf's board (a bench ignores it)
          default: 0.03
      additionalProperties: false
      type: object
      required:
      - kind
      - top_m
      - edge_m
      title: SurfaceSpec
      description: 'A surface as measured in the workplace: a bench (solid from the floor to its top)
        or a shelf

        (a board `thickness_m` thick with free space beneath), its top `top_m` above the floor and its

        near edge `edge_m` forward of the ankle. It reaches away from the worker.'
    Surfaces:
      properties:
        start:
          anyOf:
          - $ref: '#/components/schemas/SurfaceSpec'
          - type: 'null'
        end:
          anyOf:
          - $ref: '#/components/schemas/SurfaceSpec'
          - type: 'null'
      additionalProperties: false
      type: object
      title: Surfaces
      description: 'The surface the box rests on at the start and at the end; null: the floor, or nothing.'
    Task:
      properties:
        name:
          type: string
          maxLength: 200
          title: Name
          default: lift
        preset:
          type: string
          enum:
          - default
          - seed
          title: Preset
          description: 'Which defaults fill the fields a task leaves out. "default": a 1.70 m, 65 kg person
            (de Leva 1996), lifting ranges of motion, limits enforced on the whole trajectory. "seed":
            the seed paper''s problem (Table 3 body, AAOS ranges, limits at the 10 time sequences only).'
          default: default
        box:
          $ref: '#/components/schemas/Box'
        start:
          $ref: '#/components/schemas/Point'
        end:
          $ref: '#/components/schemas/Point'
        duration:
          type: number
          maximum: 10.0
          minimum: 0.3
          title: Duration
          description: s
        subject:
          oneOf:
          - type: string
            const: seed
          - $ref: '#/components/schemas/ScaledSubject'
          - $ref: '#/components/schemas/ExplicitSubject'
          title: Subject
        ranges:
          type: string
          enum:
          - lifting
          - aaos
          title: Ranges
          description: 'Ranges of motion: "lifting" (weight-bearing lifts: ankle dorsiflexion 40°, knee
            0-150°, trunk-thigh 150°) or "aaos" (passive goniometric normal values, as the seed preset).'
          default: lifting
        objective:
          oneOf:
          - type: string
            enum:
            - human_lift
            - ankle_torque
            - dynamic_effort
            - tma_constraint
            - calibrated
          - $ref: '#/components/schemas/WeightedObjective'
          - $ref: '#/components/schemas/CalibrationObjective'
          title: Objective
          description: 'The objective: "human_lift" (default preset: dynamic effort, the neutral posture
            weighted more towards placement, a joint-limit penalty; docs/engine.md, "Objective"), "ankle_torque"
            (seed eq. 14; the seed preset), "dynamic_effort", "tma_constraint", "calibrated", {"weights":
            {...}}, or {"calibration": "<name or id of one of your calibrations>"} (docs/calibration.md).'
          default: human_lift
        technique:
          type: string
          enum:
          - free
          - squat
          - stoop
          title: Technique
          description: 'Lifting technique at lift-off (t = 0), by the Stoop-Squat-Index (Schmid 2022,
            Arch Physiother 12:8; 0 full squat, 100 full stoop): "free" (the objective decides), "squat"
            (index at most 30) or "stoop" (index at least 90). docs/engine.md, "Technique".'
          default: free
        grip:
          anyOf:
          - $ref: '#/components/schemas/Grip'
          - type: string
            enum:
            - sides
            - wrist
          title: Grip
          description: 'The box centre relative to the wrist, m (x forward, y up), or a named grip: "sides"
            (default: hands on the lateral faces at the box centre''s height, the centre 3 cm ahead of
            the wrist) or "wrist" (the seed''s box, centred on the wrist; the seed preset). The box''s
            mass, its outline and its load moment at the wrist follow the grip; NIOSH H and V stay at
            the hands.'
        balance:
          type: string
          enum:
          - feet
          - none
          title: Balance
          description: 'Balance as a constraint: "feet" (default preset: the centre of pressure of body
            and box stays on the feet, 1 cm inside heel and toe, at the time sequences and, with limit_checks
            "adaptive", on every sample) or "none" (the seed preset: not constrained; the seed''s ankle
            objective stands for balance). docs/engine.md, "Balance".'
          default: feet
        surfaces:
          anyOf:
          - type: string
            enum:
            - derived
            - none
          - $ref: '#/components/schemas/Surfaces'
          title: Surfaces
          description: 'The start and end surfaces as obstacles: "derived" (default: the surface each
            box rests on, from the box''s outline at t = 0 and t = T, a bench reaching to the box''s near
            face; neither box nor body may pass into it), "none" (only the floor), or the surfaces as
            measured, {"start": S, "end": S}, S null or {"kind": "bench" | "shelf", "top_m", "edge_m",
            "thickness_m"}. docs/workplace.md, "Surfaces".'
          default: derived
        postures:
          anyOf:
          - $ref: '#/components/schemas/Postures'
          - type: 'null'
          description: 'Observed postures, {"start": {joint: deg}, "end": {...}, "during": [{"t": s, "angles":
            {...}}], "tolerance_deg": 5}: matched as closely as the body, surfaces and balance allow,
            each angle moved by at most tolerance_deg; the result''s postures_adjusted says by how much
            (docs/postures.md).'
        transcription:
          oneOf:
          - $ref: '#/components/schemas/PaperTranscription'
          - $ref: '#/components/schemas/CollocationTranscription'
          title: Transcription
          discriminator:
            propertyName: kind
            mapping:
              collocation: '#/components/schemas/CollocationTranscription'
              paper: '#/components/schemas/PaperTranscription'
        ergonomics:
          $ref: '#/components/schemas/Ergonomics'
        capacity:
          type: string
          enum:
          - read
          - held
          - free
          title: Capacity
          description: 'The subject''s strength in the solve (docs/capacity.md, "In the solve"): "read"
            (default: constant torque limits, strength read from the motion), "held" (passive tissue in
            the dynamics, the subject''s strength held at hip, knee and ankle, relaxed by the factor a
            task beyond it needs) or "free" (no limit at hip, knee and ankle). The seed preset keeps its
            own limits.'
          default: read
      additionalProperties: false
      type: object
      required:
      - box
      - start
      - end
      - duration
      title: Task
    TaskOptions:
      properties:
        postures:
          items:
            type: string
            enum:
            - start
            - end
          type: array
          maxItems: 2
          title: Postures
          description: the ends whose recorded joint angles go into the task's postures, matched within
            a tolerance (docs/postures.md)
        during:
          anyOf:
          - items:
              type: number
              exclusiveMaximum: 1.0
              exclusiveMinimum: 0.0
            type: array
            maxItems: 3
          - type: 'null'
          title: During
          description: 'fractions of the lift at which the recording''s joint angles become postures.during
            frames; left out: one frame at half time (0.5) when `postures` names an end, none otherwise'
        body:
          type: string
          enum:
          - scaled
          - recording
          title: Body
          description: '"recording": the subject carries the recording''s segment lengths (subject.segments_m)'
          default: scaled
      additionalProperties: false
      type: object
      title: TaskOptions
      description: Optional body of POST /measurements/{id}/task (measure/task.py, extract_task).
    Trajectory:
      properties:
        t:
          items:
            type: number
          type: array
          title: T
          description: s, uniform from 0 to duration inclusive
        joint_angles_deg:
          $ref: '#/components/schemas/JointSeries'
        joint_torques_Nm:
          $ref: '#/components/schemas/JointSeries'
          description: net joint torque from inverse dynamics
        joint_torques_static_Nm:
          anyOf:
          - $ref: '#/components/schemas/JointSeries'
          - type: 'null'
        active_torques_Nm:
          anyOf:
          - $ref: '#/components/schemas/JointSeries'
          - type: 'null'
          description: 'the muscles'' part of the net joint torque: net − passive (N·m)'
        passive_torques_Nm:
          anyOf:
          - $ref: '#/components/schemas/JointSeries'
          - type: 'null'
          description: what passive tissue carries at each posture (Riener & Edrich 1999; model/passive.py),
            N·m; net = active + passive
        points:
          additionalProperties:
            items:
              prefixItems:
              - type: number
              - type: number
              type: array
              maxItems: 2
              minItems: 2
            type: array
          type: object
          title: Points
          description: ankle, knee, hip, shoulder, elbow, wrist → [x, y] per sample
        body_com:
          additionalProperties:
            items:
              prefixItems:
              - type: number
              - type: number
              type: array
              maxItems: 2
              minItems: 2
            type: array
          type: object
          title: Body Com
          description: every body of model.bodies → [x, y] per sample
        body_angle_deg:
          additionalProperties:
            items:
              type: number
            type: array
          type: object
          title: Body Angle Deg
          description: absolute orientation of each body, CCW from +x
        box_com:
          items:
            prefixItems:
            - type: number
            - type: number
            type: array
            maxItems: 2
            minItems: 2
          type: array
          title: Box Com
        box_corners:
          items:
            items:
              prefixItems:
              - type: number
              - type: number
              type: array
              maxItems: 2
              minItems: 2
            type: array
          type: array
          title: Box Corners
          description: per sample, the box outline as 4 [x, y] corners
        tma:
          items:
            type: number
          type: array
          title: Tma
          description: 'total moment arm (seed eq. (23)): whole-body COM x per sample, m'
        com:
          anyOf:
          - items:
              prefixItems:
              - type: number
              - type: number
              type: array
              maxItems: 2
              minItems: 2
            type: array
          - type: 'null'
          title: Com
      additionalProperties: true
      type: object
      required:
      - t
      - joint_angles_deg
      - joint_torques_Nm
      - points
      - body_com
      - body_angle_deg
      - box_com
      - box_corners
      - tma
      title: Trajectory
      description: Dense samples of the solution's own continuous representation.
    WeightedObjective:
      properties:
        weights:
          additionalProperties:
            type: number
            maximum: 1000.0
            minimum: 0.0
          propertyNames:
            enum:
            - ankle_torque
            - dynamic_effort
            - joint_acceleration
            - neutral_posture
            - joint_limits
            - placement_posture
            - low_back
          type: object
          title: Weights
      additionalProperties: false
      type: object
      required:
      - weights
      title: WeightedObjective
      description: 'A weighted sum of the library''s terms (problem/objectives.py), e.g. {"ankle_torque":
        1,

        "dynamic_effort": 0.1}. Without "dynamic_effort", 0.1 × the ankle weight is added; without

        "joint_acceleration", 1e-4 (both reported in solver.secondary_term).'
    FieldError:
      properties:
        field:
          description: dotted path of the bad input, e.g. "box.mass"
          title: Field
          type: string
        message:
          title: Message
          type: string
      required:
      - field
      - message
      title: FieldError
      type: object
    Problem:
      description: 'application/problem+json (RFC 9457). Extra members: `errors` (422), `limit` (413/429/422).'
      properties:
        type:
          default: about:blank
          title: Type
          type: string
        title:
          title: Title
          type: string
        status:
          title: Status
          type: integer
        detail:
          anyOf:
          - type: string
          - type: 'null'
          default: null
          title: Detail
        instance:
          anyOf:
          - type: string
          - type: 'null'
          default: null
          title: Instance
        errors:
          anyOf:
          - items:
              $ref: '#/components/schemas/FieldError'
            type: array
          - type: 'null'
          default: null
          title: Errors
        limit:
          anyOf:
          - type: string
          - type: 'null'
          default: null
          description: name of the configured limit that was hit
          title: Limit
      required:
      - title
      - status
      title: Problem
      type: object
    MeasuredBox:
      additionalProperties: false
      properties:
        mass_kg:
          maximum: 60
          minimum: 0
          title: Mass Kg
          type: number
        depth_m:
          anyOf:
          - exclusiveMinimum: 0
            maximum: 1.5
            type: number
          - type: 'null'
          default: null
          title: Depth M
        height_m:
          anyOf:
          - exclusiveMinimum: 0
            maximum: 1.5
            type: number
          - type: 'null'
          default: null
          title: Height M
      required:
      - mass_kg
      title: MeasuredBox
      type: object
    MeasuredSubject:
      additionalProperties: false
      properties:
        stature_m:
          anyOf:
          - maximum: 2.2
            minimum: 1.2
            type: number
          - type: 'null'
          default: null
          title: Stature M
        mass_kg:
          anyOf:
          - maximum: 160
            minimum: 30
            type: number
          - type: 'null'
          default: null
          title: Mass Kg
        sex:
          anyOf:
          - enum:
            - male
            - female
            type: string
          - type: 'null'
          default: null
          title: Sex
      title: MeasuredSubject
      type: object
    MeasuredLift:
      additionalProperties: false
      properties:
        format:
          const: liftsim.measured_lift/1
          default: liftsim.measured_lift/1
          title: Format
          type: string
        name:
          default: measured lift
          maxLength: 200
          title: Name
          type: string
        source:
          anyOf:
          - maxLength: 2000
            type: string
          - type: 'null'
          default: null
          title: Source
        subject:
          $ref: '#/components/schemas/MeasuredSubject'
        box:
          anyOf:
          - $ref: '#/components/schemas/MeasuredBox'
          - type: 'null'
          default: null
        floor_y_m:
          anyOf:
          - maximum: 1000.0
            minimum: -1000.0
            type: number
          - type: 'null'
          default: null
          title: Floor Y M
        t_s:
          items:
            maximum: 86400.0
            minimum: -86400.0
            type: number
          maxItems: 100000
          minItems: 3
          title: T S
          type: array
        points:
          anyOf:
          - additionalProperties:
              items:
                items:
                  maximum: 1000.0
                  minimum: -1000.0
                  type: number
                maxItems: 2
                minItems: 2
                type: array
              type: array
            propertyNames:
              enum:
              - ankle
              - knee
              - hip
              - shoulder
              - elbow
              - wrist
              - heel
              - toe
            type: object
          - type: 'null'
          default: null
          title: Points
        body_angle_deg:
          anyOf:
          - additionalProperties:
              items:
                maximum: 3600.0
                minimum: -3600.0
                type: number
              type: array
            propertyNames:
              enum:
              - shank
              - thigh
              - trunk
              - upper_arm
              - forearm
            type: object
          - type: 'null'
          default: null
          title: Body Angle Deg
        joint_angles_deg:
          anyOf:
          - additionalProperties:
              items:
                maximum: 3600.0
                minimum: -3600.0
                type: number
              type: array
            propertyNames:
              enum:
              - ankle
              - knee
              - hip
              - shoulder
              - elbow
            type: object
          - type: 'null'
          default: null
          title: Joint Angles Deg
        box_com:
          anyOf:
          - items:
              items:
                maximum: 1000.0
                minimum: -1000.0
                type: number
              maxItems: 2
              minItems: 2
              type: array
            type: array
          - type: 'null'
          default: null
          title: Box Com
        grf_N:
          anyOf:
          - items:
              items:
                maximum: 100000.0
                minimum: -100000.0
                type: number
              maxItems: 2
              minItems: 2
              type: array
            type: array
          - type: 'null'
          default: null
          title: Grf N
        cop_x_m:
          anyOf:
          - items:
              maximum: 1000.0
              minimum: -1000.0
              type: number
            type: array
          - type: 'null'
          default: null
          title: Cop X M
        reference_series:
          anyOf:
          - additionalProperties:
              items:
                maximum: 1000000000.0
                minimum: -1000000000.0
                type: number
              type: array
            propertyNames:
              maxLength: 100
            type: object
          - type: 'null'
          default: null
          title: Reference Series
      required:
      - t_s
      title: MeasuredLift
      type: object
  securitySchemes:
    APIKeyHeader:
      type: apiKey
      description: required when LIFTSIM_API_KEYS is set
      in: header
      name: X-API-Key
